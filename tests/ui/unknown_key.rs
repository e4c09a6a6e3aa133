#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/unknown_key.toml")]
pub struct Robot;

fn main() {}

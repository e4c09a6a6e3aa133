#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/unknown_name.toml")]
pub struct Robot;

fn main() {}

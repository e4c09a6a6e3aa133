#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/limits_reversed.toml")]
pub struct Robot;

fn main() {}

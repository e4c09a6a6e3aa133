#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/unknown_convention.toml")]
pub struct Robot;

fn main() {}

#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/does_not_exist.toml")]
pub struct Robot;

fn main() {}

#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/prismatic_in_angle.toml")]
pub struct Robot;

fn main() {}

#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/unknown_angle_unit.toml")]
pub struct Robot;

fn main() {}

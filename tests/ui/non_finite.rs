#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/non_finite.toml")]
pub struct Robot;

fn main() {}

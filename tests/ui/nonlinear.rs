#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/nonlinear.toml")]
pub struct Robot;

fn main() {}

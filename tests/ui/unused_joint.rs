#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/unused_joint.toml")]
pub struct Robot;

fn main() {}

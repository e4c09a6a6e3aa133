#[derive(kinematics::Robot)]
pub struct Robot;

fn main() {}

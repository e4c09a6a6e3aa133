#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/ik_structure_mismatch.toml")]
pub struct Robot;

fn main() {}

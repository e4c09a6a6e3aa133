#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/bad_ik_row.toml")]
pub struct Robot;

fn main() {}

#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/duplicate_names.toml")]
pub struct Robot;

fn main() {}

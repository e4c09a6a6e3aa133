#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/revolute_in_length.toml")]
pub struct Robot;

fn main() {}

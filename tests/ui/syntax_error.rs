#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/syntax_error.toml")]
pub struct Robot;

fn main() {}

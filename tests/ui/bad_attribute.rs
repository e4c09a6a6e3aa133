#[derive(kinematics::Robot)]
#[robot(file = "ui/toml/valid.toml")]
pub struct Robot;

#[derive(kinematics::Robot)]
#[robot(path = 42)]
pub struct Robot2;

#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/valid.toml")]
#[robot(path = "ui/toml/valid.toml")]
pub struct Robot3;

fn main() {}

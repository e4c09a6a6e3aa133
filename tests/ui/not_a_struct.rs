#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/valid.toml")]
pub enum Robot {
    A,
}

fn main() {}

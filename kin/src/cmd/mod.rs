//! One module per subcommand.

pub mod fk;
pub mod jacobian;
pub mod robots;

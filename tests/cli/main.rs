//! The `lingo` command as a user runs it.

mod commands;
mod generate;
mod train;

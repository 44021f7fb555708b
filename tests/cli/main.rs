//! The `lingo` command as a user runs it.

mod commands;
mod consistency;
mod generate;
mod readme;
mod support;
mod sweep;
mod train;

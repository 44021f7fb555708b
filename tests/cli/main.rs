//! The `lingo` command as a user runs it.

#[path = "../support/chat_server.rs"]
mod chat_server;
mod commands;
mod consistency;
mod generate;
mod readme;
mod support;
mod sweep;
mod train;

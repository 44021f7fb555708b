//! `lingo schema`.

use std::process::ExitCode;

use anyhow::Result;

use super::args::SchemaFormat;

pub fn print(name: Option<&str>, format: SchemaFormat, list: bool) -> Result<ExitCode> {
    if list {
        for n in lingo::envs::schema_names() {
            let s = lingo::envs::schema(n).expect("registered");
            let kind = if s.is_controller() {
                "controller"
            } else {
                "reward"
            };
            println!(
                "{n:24} {kind:10} {}",
                s.description.split(". ").next().unwrap_or("")
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let schema = super::load_schema(name.unwrap_or_default())?;
    match format {
        SchemaFormat::Toml => print!("{}", schema.to_toml()),
        SchemaFormat::Md => print!("{}", schema.to_markdown()),
    }
    Ok(ExitCode::SUCCESS)
}

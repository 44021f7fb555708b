//! The LLM layer: the HTTP client against a real server, the prompts and
//! the bundled transcripts.

/// The pipeline's view of a bundled robot, as the CLI builds it.
fn reward_robot(robot: lingo::envs::Robot) -> lingo::llm::RewardRobot {
    lingo::llm::RewardRobot {
        key: robot.name().into(),
        reward_schema: robot.reward_schema(),
        baseline_schema: robot.baseline_schema(),
    }
}

mod http;
mod prompts;
mod transcripts;

//! Trains the paper's Q-PAMDP(1) on Robot Soccer Goal, evaluates it greedily, saves it, and steps
//! an environment by hand (the README's Rust example).

use std::ops::ControlFlow;
use std::path::Path;

use pamdp_agents::{AgentPreset, Session};
use pamdp_core::ParamAction;
use pamdp_domains::platform::{HOP, RUN};
use pamdp_domains::{Domain, EnvSpec, Variant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // One training run, exactly `pamdp train --preset goal-qpamdp1-orig --seed 0`.
    let mut session = Session::new(AgentPreset::builtin("goal-qpamdp1-orig")?, 0)?;
    let mut goals = 0_u32;
    session.train(20_000, &mut |record, _| {
        goals += u32::from(record.success); // every training episode's record, eNAC rollouts included
        ControlFlow::Continue(())
    })?;
    let greedy = session.evaluate(1000)?; // τ = 0, Σ = 0, on a separately seeded environment
    println!("goals while training: {goals} of 20000; greedy P(goal) {:.3}", greedy.success_rate);
    session.save(Path::new("goal-agent.json"))?; // `pamdp train --resume goal-agent.json` goes on

    // An environment from the one factory: Platform's gym port with live noise seeded by 42.
    let mut env = EnvSpec::new(Domain::Platform, Variant::GymPort).live(42);
    env.reset(None);
    let step = env.step(&ParamAction::new(RUN, [30.0]))?; // (a, x): an action and its own parameters
    println!("run(30): reward {:.4} after {} frames", step.reward, step.frames);
    let step = env.step(&ParamAction::new(HOP, [900.0]))?;
    assert_eq!(step.executed, [720.0]); // the gym port clips to the action's bounds
    Ok(())
}

//! Temporary probe (to be deleted).
#![allow(missing_docs)]
#[path = "update.rs"]
#[allow(dead_code)]
mod update;
fn main() {
    for name in ["platform-mpdqn", "goal-mpdqn"] {
        let b = update::pdqn_bench(name);
        println!("{name}: nominal {} cheap {} work: {}", update::pdqn_update_flops(&b.nets, 128), update::mpdqn_cheap_update_flops(&b.nets, 128),
            format!("{:?}", b.nets.q.work(128)).contains("cheap: Some"));
    }
}

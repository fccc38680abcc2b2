//! Networks and agents built from the reference's recorded tensors (PyTorch `named_parameters`).

use pamdp_core::Tolerance;
use pamdp_deep::nets::{Critic, PassthroughNet, QArch, QNet};
use pamdp_deep::replay::ReplayMemory;
use pamdp_nn::{Activation, Linear, Mlp};
use serde_json::Value;

use super::golden::{f32s, shape};

/// The tensors of one recorded network, by name.
pub struct Tensors(pub Vec<(String, Vec<usize>, Vec<f32>)>);

impl Tensors {
    /// The list `[{name, shape, values}, …]`.
    pub fn of(list: &Value) -> Tensors {
        Tensors(
            list.as_array()
                .expect("a list of tensors")
                .iter()
                .filter(|t| !t.get("grad").is_some_and(Value::is_null))
                .map(|t| {
                    let name = t["name"].as_str().unwrap().to_owned();
                    let v = if t.get("values").is_some() { &t["values"] } else { &t["grad"] };
                    (name, shape(v), f32s(v))
                })
                .collect(),
        )
    }

    /// The values of `name`.
    pub fn get(&self, name: &str) -> &[f32] {
        &self.0.iter().find(|(n, _, _)| n == name).unwrap_or_else(|| panic!("no tensor {name}")).2
    }

    fn shape_of(&self, name: &str) -> &[usize] {
        &self.0.iter().find(|(n, _, _)| n == name).unwrap_or_else(|| panic!("no tensor {name}")).1
    }

    /// The dense layer `prefix.weight`, `prefix.bias`.
    pub fn linear(&self, prefix: &str) -> Linear {
        let w = format!("{prefix}.weight");
        let s = self.shape_of(&w);
        Linear::from_parts(s[1], s[0], self.get(&w).to_vec(), self.get(&format!("{prefix}.bias")).to_vec()).unwrap()
    }

    /// Two layers stacked along the outputs (`a` first): one layer computing both.
    pub fn stacked(&self, a: &str, b: &str) -> Linear {
        let (la, lb) = (self.linear(a), self.linear(b));
        let mut w = la.weight().to_vec();
        w.extend_from_slice(lb.weight());
        let mut bias = la.bias().to_vec();
        bias.extend_from_slice(lb.bias());
        Linear::from_parts(la.inputs(), la.outputs() + lb.outputs(), w, bias).unwrap()
    }
}

/// The recorded Q-network (`actor`) of a P-DQN-family agent.
pub fn q_net(list: &Value, arch: QArch, state_dim: usize, offsets: &[usize]) -> QNet {
    let t = Tensors::of(list);
    let nets = match arch {
        QArch::Joint | QArch::MultiPass => {
            vec![Mlp { layers: vec![t.linear("layers.0"), t.linear("layers.1")], activation: Activation::Relu }]
        }
        QArch::Split => (0..offsets.len() - 1)
            .map(|k| Mlp {
                layers: vec![
                    t.linear(&format!("split_networks.{k}.layers.0")),
                    t.linear(&format!("split_networks.{k}.layers.1")),
                ],
                activation: Activation::Relu,
            })
            .collect(),
    };
    QNet { arch, state_dim, offsets: offsets.to_vec(), nets }
}

/// The recorded parameter network (`actor_param`).
pub fn param_net(list: &Value) -> PassthroughNet {
    let t = Tensors::of(list);
    PassthroughNet {
        mlp: Mlp {
            layers: vec![t.linear("layers.0"), t.linear("action_parameters_output_layer")],
            activation: Activation::Relu,
        },
        passthrough: t.linear("action_parameters_passthrough_layer"),
    }
}

/// The recorded PA-DDPG actor: the hidden layers, then both heads as one layer (scores first).
pub fn paddpg_actor(list: &Value) -> PassthroughNet {
    let t = Tensors::of(list);
    PassthroughNet {
        mlp: Mlp {
            layers: vec![
                t.linear("layers.0"),
                t.linear("layers.1"),
                t.stacked("action_output_layer", "action_parameters_output_layer"),
            ],
            activation: Activation::LEAKY_RELU,
        },
        passthrough: t.linear("action_parameters_passthrough_layer"),
    }
}

/// The recorded PA-DDPG critic.
pub fn critic(list: &Value, state_dim: usize) -> Critic {
    let t = Tensors::of(list);
    Critic {
        mlp: Mlp {
            layers: vec![t.linear("layers.0"), t.linear("layers.1"), t.linear("output_layer")],
            activation: Activation::LEAKY_RELU,
        },
        state_dim,
    }
}

/// The architecture of a recorded agent name.
pub fn arch_of(agent: &str) -> QArch {
    match agent {
        "pdqn" => QArch::Joint,
        "mpdqn" => QArch::MultiPass,
        "spdqn" => QArch::Split,
        other => panic!("not a P-DQN-family agent: {other}"),
    }
}

/// [`Tolerance::DEEP`] elementwise (quantities of order one).
pub fn assert_close(what: &str, got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(Tolerance::DEEP.close(f64::from(*g), f64::from(*w)), "{what}[{i}]: {g} vs {w}");
    }
}

/// `max|got − want| ≤ 1e-4·max|want|` (small quantities: gradients, δ, Adam moments).
pub fn assert_normwise(what: &str, got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(0.0f32, |m, w| m.max(w.abs()));
    let worst = got.iter().zip(want).fold(0.0f32, |m, (g, w)| m.max((g - w).abs()));
    assert!(worst <= 1e-4 * scale || worst == 0.0, "{what}: max |d| {worst} vs max |ref| {scale}");
}

/// The recorded replay memory of an `update_*` file, in a memory of exactly its size.
pub fn memory_of(file: &Value) -> ReplayMemory {
    let mem = &file["replay_memory"];
    let n = mem["nb_entries"].as_u64().unwrap() as usize;
    let (s, a, r, s2, t) = (
        f32s(&mem["states"]),
        f32s(&mem["actions"]),
        f32s(&mem["rewards"]),
        f32s(&mem["next_states"]),
        f32s(&mem["terminals"]),
    );
    let (ns, width) = (s.len() / n, a.len() / n);
    let mut memory = ReplayMemory::new(n, ns, width).unwrap();
    for i in 0..n {
        memory
            .push(
                &s[i * ns..(i + 1) * ns],
                &a[i * width..(i + 1) * width],
                r[i],
                &s2[i * ns..(i + 1) * ns],
                t[i] != 0.0,
            )
            .unwrap();
    }
    memory
}

//! Render smoke tests on both domains, from golden episodes and from episodes of a policy: every file is written, the PNG and GIF decode with the expected size, the GIF has
//! one frame per trajectory frame, the SVG parses and the CSV has one row per frame. And the
//! pixel test: in hand-made states the entities are drawn where the view puts them.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;
use pamdp_core::{ActMode, ObservationError, ParamAction, Policy};
use pamdp_domains::replay::parse_episode;
use pamdp_domains::{Domain, EnvSpec, Variant};
use pamdp_render::paint::{BALL_WHITE, OPPONENT_RED, PLAYER_BLUE};
use pamdp_render::{FrameRenderer, RenderOptions, Trajectory, from_golden, record_policy, render_episode};
use plotters::style::RGBColor;

fn golden(domain: Domain, k: usize) -> Trajectory {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../data/golden/{domain}.jsonl"));
    let text = std::fs::read_to_string(path).unwrap();
    let line = text.lines().nth(k).unwrap();
    from_golden(&parse_episode(line, k + 1).unwrap()).unwrap()
}

/// Goal: kicks the ball forward, then shoots at the far post; Platform: runs, then hops.
struct Scripted {
    domain: Domain,
    decisions: usize,
}

impl Policy for Scripted {
    fn observation_dim(&self) -> usize {
        0
    }

    fn num_actions(&self) -> usize {
        3
    }

    fn param_dim(&self, a: usize) -> usize {
        if self.domain == Domain::Goal && a == 0 { 2 } else { 1 }
    }

    fn act(&mut self, _: &[f64], _: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError> {
        let first = self.decisions == 0;
        self.decisions += 1;
        match (self.domain, first) {
            (Domain::Goal, true) => action.set(0, &[14.0, 0.0]),
            (Domain::Goal, false) => action.set(2, &[6.5]),
            (Domain::Platform, true) => action.set(0, &[25.0]),
            (Domain::Platform, false) => action.set(1, &[300.0]),
        }
        Ok(())
    }
}

fn policy_episode(spec: EnvSpec, seed: u64) -> Trajectory {
    record_policy(&mut Scripted { domain: spec.domain, decisions: 0 }, spec, seed, false).unwrap()
}

/// Renders `t` and checks every file.
fn check_render(t: &Trajectory, options: RenderOptions) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("nested/out");
    let files = render_episode(t, &out, &options).unwrap();
    for file in files.all() {
        assert!(file.is_file(), "{} missing", file.display());
    }
    let (w, h) = options.frame_size(t.domain);
    let png = image::open(&files.png).unwrap();
    assert_eq!((png.width(), png.height()), options.still_size(t.domain));

    let decoder = GifDecoder::new(BufReader::new(File::open(&files.gif).unwrap())).unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    let simulated: u32 = t.decisions.iter().map(|d| d.frames).sum();
    assert_eq!(frames.len(), 1 + simulated as usize, "GIF frames = initial state + every simulated frame");
    assert_eq!(frames.len(), t.frame_count());
    assert_eq!(frames[0].buffer().dimensions(), (w, h));

    let svg = std::fs::read_to_string(&files.svg).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    assert_eq!(doc.root_element().attribute("width"), Some(options.still_size(t.domain).0.to_string().as_str()));
    assert!(doc.descendants().filter(|n| n.has_tag_name("circle") || n.has_tag_name("polyline")).count() > 10);

    let csv = std::fs::read_to_string(&files.csv).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), t.frame_count() + 1);
    let initial: Vec<f64> = rows[1].split(',').skip(4).map(|v| v.parse().unwrap()).collect();
    assert_eq!(initial, t.frame(0).unwrap());
}

#[test]
fn goal_golden_episode_renders() {
    let t = golden(Domain::Goal, 0);
    assert!(t.decisions.len() > 1);
    check_render(&t, RenderOptions::default());
}

#[test]
fn platform_golden_episode_renders() {
    let t = golden(Domain::Platform, 0);
    assert_eq!(t.outcome.as_deref(), Some("goal"));
    check_render(&t, RenderOptions::default());
}

#[test]
fn goal_policy_episode_renders_at_a_chosen_size() {
    let t = policy_episode(EnvSpec::new(Domain::Goal, Variant::Original), 3);
    assert_eq!((t.domain, t.variant), (Domain::Goal, Variant::Original));
    check_render(&t, RenderOptions { frame_size: Some((240, 300)), still_scale: 1 });
}

#[test]
fn platform_policy_episode_renders_at_a_chosen_size() {
    let t = policy_episode(EnvSpec::new(Domain::Platform, Variant::GymPort), 5);
    assert_eq!(t.domain, Domain::Platform);
    check_render(&t, RenderOptions { frame_size: Some((480, 160)), still_scale: 3 });
}

fn pixel(rgb: &[u8], width: u32, (x, y): (i32, i32)) -> RGBColor {
    let i = 3 * (usize::try_from(y).unwrap() * width as usize + usize::try_from(x).unwrap());
    RGBColor(rgb[i], rgb[i + 1], rgb[i + 2])
}

#[test]
fn goal_entities_are_drawn_where_the_view_puts_them() {
    let mut renderer = FrameRenderer::for_domain(Domain::Goal);
    let (width, _) = renderer.size();
    let view = renderer.view(Domain::Goal);
    let mut state = [0.0; 14];
    let (player, keeper, ball) = ((4.0, -9.0), (16.0, 6.0), (9.0, 11.0));
    [state[0], state[1], state[5], state[6], state[10], state[11]] =
        [player.0, player.1, keeper.0, keeper.1, ball.0, ball.1];
    // The documented transform at 360×440: 13.0625 px per unit, the world's left edge
    // (x = -1) at column 20.375, its top (y = 16) at row 0.
    assert_eq!(view.to_pixel(player.0, player.1), (86, 327));
    let rgb = renderer.rgb_array(Domain::Goal, &state).unwrap().to_vec();
    for ((x, y), colour, name) in
        [(player, PLAYER_BLUE, "player"), (keeper, OPPONENT_RED, "keeper"), (ball, BALL_WHITE, "ball")]
    {
        let at = view.to_pixel(x, y);
        assert_eq!(pixel(&rgb, width, at), colour, "{name} at {at:?}");
    }
    // Moving the player moves its pixels: its old centre is grass now.
    state[1] = 9.0;
    let moved = renderer.rgb_array(Domain::Goal, &state).unwrap();
    assert_ne!(pixel(moved, width, view.to_pixel(player.0, player.1)), PLAYER_BLUE);
    assert_eq!(pixel(moved, width, view.to_pixel(player.0, 9.0)), PLAYER_BLUE);
}

#[test]
fn platform_entities_are_drawn_where_the_view_puts_them() {
    let mut renderer = FrameRenderer::new(720, 200).unwrap();
    let view = renderer.view(Domain::Platform);
    let state = [130.0, 90.0, 0.0, 0.0, 40.0, 30.0, 800.0, -30.0];
    let rgb = renderer.rgb_array(Domain::Platform, &state).unwrap();
    // Boxes are drawn from their lower-left corner; their centres are solid.
    assert_eq!(pixel(rgb, 720, view.to_pixel(140.0, 105.0)), PLAYER_BLUE);
    assert_eq!(pixel(rgb, 720, view.to_pixel(50.0, 50.0)), OPPONENT_RED);
    assert_eq!(pixel(rgb, 720, view.to_pixel(810.0, 50.0)), OPPONENT_RED);
    assert_ne!(pixel(rgb, 720, view.to_pixel(140.0, 60.0)), PLAYER_BLUE);
}

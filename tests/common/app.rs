//! Headless Apps for the plugin tests, and for the measuring examples (`#[path]`-included).
#![allow(dead_code)]

use std::time::Duration;

use bevy::asset::AssetPlugin;
use bevy::mesh::MeshPlugin;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_hand::plugin::skin_surface;
use bevy_hand::prelude::*;

/// `MinimalPlugins`, transforms and the hand plugin, every update advancing virtual time by
/// `frame`. With `meshes`, also `AssetPlugin` and `MeshPlugin`, so `Assets<Mesh>` exists and
/// the mesh upload stage runs.
pub fn headless_app(frame: Duration, meshes: bool) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin));
    if meshes {
        app.add_plugins((AssetPlugin::default(), MeshPlugin));
    }
    app.add_plugins(HandPlugin::default())
        .insert_resource(TimeUpdateStrategy::ManualDuration(frame));
    app
}

/// Updates, without stepping, until every hand of `hands` has its skin (built on the async
/// compute pool).
pub fn wait_for_skins(app: &mut App, hands: &[Entity]) {
    app.world_mut().resource_mut::<HandSettings>().enabled = false;
    let start = std::time::Instant::now();
    while hands
        .iter()
        .any(|&h| skin_surface(app.world(), h).is_none())
    {
        assert!(
            start.elapsed().as_secs() < 300,
            "the skin never finished building"
        );
        app.update();
        std::thread::sleep(Duration::from_millis(5));
    }
    app.world_mut().resource_mut::<HandSettings>().enabled = true;
}

/// How many tissue meshes (`SoftTissue` entities, soft balls' included) the App has.
pub fn soft_tissue_count(app: &mut App) -> usize {
    let world = app.world_mut();
    world.query::<&SoftTissue>().iter(world).count()
}

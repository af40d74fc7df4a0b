//! Loading a [`HandModel`] from a `.hand.ron` file through Bevy's asset server.

use bevy::asset::{AssetLoader, LoadContext, io::Reader};
use bevy::prelude::*;
use thiserror::Error;

use crate::anatomy::{HandModel, HandModelReadError};

use super::components::Hand;

/// A hand model loaded from a `.hand.ron` file.
#[derive(Asset, TypePath, Clone, Debug)]
pub struct HandModelAsset {
    /// The validated model.
    pub model: HandModel,
}

/// Put this beside a [`Hand`] to give it the model of a `.hand.ron` asset. It is applied when
/// the asset loads and again whenever the file changes.
#[derive(Component, Clone, Debug, Reflect)]
#[reflect(Component)]
pub struct HandModelHandle(pub Handle<HandModelAsset>);

/// Reads `.hand.ron` files.
#[derive(Default, TypePath)]
pub struct HandModelLoader;

/// Why a `.hand.ron` file could not be loaded.
#[derive(Debug, Error)]
pub enum HandModelLoaderError {
    /// The file could not be read.
    #[error("could not read hand model: {0}")]
    Io(#[from] std::io::Error),
    /// The file is not UTF-8.
    #[error("hand model is not UTF-8: {0}")]
    Utf8(#[from] std::str::Utf8Error),
    /// Malformed RON or an invalid value.
    #[error(transparent)]
    Read(#[from] HandModelReadError),
}

impl AssetLoader for HandModelLoader {
    type Asset = HandModelAsset;
    type Settings = ();
    type Error = HandModelLoaderError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        _context: &mut LoadContext<'_>,
    ) -> Result<HandModelAsset, HandModelLoaderError> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await?;
        let model = HandModel::from_ron(std::str::from_utf8(&bytes)?)?;
        Ok(HandModelAsset { model })
    }

    fn extensions(&self) -> &[&str] {
        &["hand.ron"]
    }
}

/// Copies loaded or changed model assets into the hands that reference them.
pub(crate) fn apply_model_assets(
    mut events: MessageReader<AssetEvent<HandModelAsset>>,
    assets: Res<Assets<HandModelAsset>>,
    mut hands: Query<(&mut Hand, Ref<HandModelHandle>)>,
) {
    let mut changed = Vec::new();
    for event in events.read() {
        if let AssetEvent::LoadedWithDependencies { id } | AssetEvent::Modified { id } = event {
            changed.push(*id);
        }
    }
    for (mut hand, handle) in &mut hands {
        let id = handle.0.id();
        if !(handle.is_added() || changed.contains(&id)) {
            continue;
        }
        if let Some(asset) = assets.get(id)
            && hand.model != asset.model
        {
            hand.model = asset.model.clone();
        }
    }
}

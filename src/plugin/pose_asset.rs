//! Loading a [`PoseLibrary`] from a `.poses.ron` file through Bevy's asset server, hot
//! reloaded like the model: the panel's pose picker lists what the file holds now.

use bevy::asset::{AssetLoader, LoadContext, io::Reader};
use bevy::prelude::*;
use thiserror::Error;

use crate::skeleton::{PoseError, PoseLibrary};

/// A pose library loaded from a `.poses.ron` file.
#[derive(Asset, TypePath, Clone, Debug)]
pub struct PoseLibraryAsset {
    /// The checked library.
    pub library: PoseLibrary,
}

/// Reads `.poses.ron` files.
#[derive(Default, TypePath)]
pub struct PoseLibraryLoader;

/// Why a `.poses.ron` file could not be loaded.
#[derive(Debug, Error)]
pub enum PoseLibraryLoaderError {
    /// The file could not be read.
    #[error("could not read pose library: {0}")]
    Io(#[from] std::io::Error),
    /// The file is not UTF-8.
    #[error("pose library is not UTF-8: {0}")]
    Utf8(#[from] std::str::Utf8Error),
    /// Malformed RON, a non-finite angle or a name used twice.
    #[error(transparent)]
    Pose(#[from] PoseError),
}

impl AssetLoader for PoseLibraryLoader {
    type Asset = PoseLibraryAsset;
    type Settings = ();
    type Error = PoseLibraryLoaderError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        _context: &mut LoadContext<'_>,
    ) -> Result<PoseLibraryAsset, PoseLibraryLoaderError> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await?;
        let library = PoseLibrary::from_ron(std::str::from_utf8(&bytes)?)?;
        Ok(PoseLibraryAsset { library })
    }

    fn extensions(&self) -> &[&str] {
        &["poses.ron"]
    }
}

//! Where a Rerun recording goes: a file, a running viewer (`--connect [URL]`), or a viewer
//! started for it (`--spawn`). A viewer that is not there is an error within seconds that says
//! how to start one, never a hang.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result, bail};

/// The viewer's default gRPC proxy, as `rerun` listens on it.
pub const DEFAULT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// How long rows wait to be batched into one chunk when writing a file.
const FILE_FLUSH_TICK: Duration = Duration::from_secs(30);

/// How long to wait for a viewer to accept a connection.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// How to start a viewer of this SDK's version.
pub const VIEWER_HINT: &str =
    "start one with `rerun` (pip install rerun-sdk==0.36.3, or cargo install rerun-cli@0.36.3)";

#[derive(Clone, Debug, PartialEq)]
pub enum Sink {
    /// Write an `.rrd` file.
    File(PathBuf),
    /// Stream to a viewer already running at this URL.
    Connect(String),
    /// Start a viewer (`rerun` on the PATH) and stream to it.
    Spawn,
}

impl Sink {
    /// The sink from the command-line flags: `--connect` (with or without a URL), `--spawn`,
    /// else the file.
    pub fn from_flags(
        file: Option<PathBuf>,
        connect: Option<Option<String>>,
        spawn: bool,
    ) -> Result<Self> {
        Ok(match (file, connect, spawn) {
            (None, Some(url), false) => Sink::Connect(url.unwrap_or_else(|| DEFAULT_URL.into())),
            (None, None, true) => Sink::Spawn,
            (Some(f), None, false) => Sink::File(f),
            (None, None, false) => {
                bail!("say where the recording goes: --out FILE.rrd, --connect [URL] or --spawn")
            }
            _ => bail!("--out, --connect and --spawn are alternatives; give one"),
        })
    }
}

/// The host and port of a `rerun+http://HOST:PORT/proxy` URL.
fn address(url: &str) -> Result<String> {
    let rest = url
        .split_once("://")
        .map(|(_, r)| r)
        .with_context(|| format!("--connect {url:?}: give a URL such as {DEFAULT_URL}"))?;
    let host_port = rest.split('/').next().unwrap_or_default();
    if !host_port.contains(':') {
        bail!("--connect {url:?}: the URL needs a port, such as {DEFAULT_URL}");
    }
    Ok(host_port.to_string())
}

/// Fails unless something accepts connections at `url` (checked before streaming, since the
/// SDK would otherwise buffer silently and wait at the end).
pub fn check_viewer(url: &str) -> Result<()> {
    use std::net::ToSocketAddrs;
    let addr = address(url)?;
    let addrs: Vec<_> = addr
        .to_socket_addrs()
        .with_context(|| format!("--connect {url}: cannot resolve {addr}"))?
        .collect();
    for a in &addrs {
        if std::net::TcpStream::connect_timeout(a, CONNECT_TIMEOUT).is_ok() {
            return Ok(());
        }
    }
    bail!("no Rerun viewer is listening at {url}; {VIEWER_HINT}, or pass --spawn")
}

/// The `rerun` executable on the PATH, if any.
pub fn viewer_on_path() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("rerun"))
        .find(|p| p.is_file())
}

/// A recording stream to `sink` with `blueprint` as its layout. For files, `file` is the path to
/// write (the caller stages it).
pub fn open(
    app_id: &'static str,
    sink: &Sink,
    file: Option<&std::path::Path>,
    blueprint: rerun::blueprint::Blueprint,
) -> Result<rerun::RecordingStream> {
    let builder = rerun::RecordingStreamBuilder::new(app_id).with_blueprint(blueprint);
    Ok(match sink {
        Sink::File(out) => {
            let path = file.unwrap_or(out);
            // Rows are batched for half a minute, so a long training log is few chunks (each
            // chunk also costs an entry in the file's footer index, which `rerun rrd verify`
            // requires).
            builder
                .batcher_config(rerun::log::ChunkBatcherConfig {
                    flush_tick: FILE_FLUSH_TICK,
                    ..rerun::log::ChunkBatcherConfig::DEFAULT
                })
                .save(path)
                .with_context(|| format!("cannot write {}", path.display()))?
        }
        Sink::Connect(url) => {
            check_viewer(url)?;
            builder
                .connect_grpc_opts(url.clone())
                .with_context(|| format!("cannot stream to the viewer at {url}"))?
        }
        Sink::Spawn => {
            if viewer_on_path().is_none() {
                bail!("--spawn needs the `rerun` viewer on the PATH; {VIEWER_HINT}");
            }
            builder.spawn().context("cannot start the Rerun viewer")?
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_viewer_is_a_quick_clear_error() {
        // A port nothing listens on: bind one, then free it.
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let url = format!("rerun+http://127.0.0.1:{port}/proxy");
        let start = std::time::Instant::now();
        let err = check_viewer(&url).unwrap_err().to_string();
        assert!(start.elapsed() < Duration::from_secs(5));
        assert!(
            err.contains("no Rerun viewer") && err.contains("rerun-sdk"),
            "{err}"
        );
        assert!(address("rerun+http://localhost/proxy").is_err());
    }

    #[test]
    fn a_listening_viewer_passes_the_check() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = listener.local_addr().unwrap().port();
        check_viewer(&format!("rerun+http://127.0.0.1:{port}/proxy")).unwrap();
    }
}

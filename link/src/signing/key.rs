//! The 32-byte signing secret and how it is loaded from a file.

use std::fmt;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// A MAVLink 2 signing key: 32 secret bytes. Its `Debug` and `Display` never show them.
#[derive(Clone, PartialEq, Eq)]
pub struct SigningKey([u8; 32]);

impl fmt::Debug for SigningKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("SigningKey(<redacted>)")
    }
}

impl fmt::Display for SigningKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("<signing key>")
    }
}

/// Why a key file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    /// The file could not be read.
    #[error("signing key {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file can be read by its group or by others.
    #[error(
        "signing key {}: mode {mode:04o} lets group or others read it; chmod 600 it",
        path.display()
    )]
    Permissions {
        /// The file.
        path: PathBuf,
        /// Its permission bits.
        mode: u32,
    },
    /// The file is empty, or its passphrase is not UTF-8.
    #[error("signing key {}: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong (never the content).
        reason: &'static str,
    },
}

impl SigningKey {
    /// A key from its 32 bytes.
    pub fn from_bytes(bytes: [u8; 32]) -> Self {
        Self(bytes)
    }

    /// A key from a passphrase, as MAVProxy's `signing setup PASSPHRASE` makes it: the SHA-256
    /// of the passphrase's UTF-8 bytes.
    pub fn from_passphrase(passphrase: &str) -> Self {
        Self(Sha256::digest(passphrase.as_bytes()).into())
    }

    /// The secret bytes (for hashing; never log them).
    pub fn bytes(&self) -> &[u8; 32] {
        &self.0
    }

    /// Loads a key file, refusing one that its group or others may access (any of the 0o077
    /// permission bits set). The content is, in this order of precedence:
    /// 1. exactly 32 bytes: the raw key;
    /// 2. 64 hexadecimal digits, surrounding whitespace allowed: the key in hex;
    /// 3. anything else: a passphrase (trailing `\n` / `\r\n` removed), hashed with SHA-256
    ///    as MAVProxy does.
    pub fn load(path: &Path) -> Result<Self, KeyError> {
        let io = |source| KeyError::Io {
            path: path.to_owned(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        check_permissions(path, &meta)?;
        let content = std::fs::read(path).map_err(io)?;
        Self::parse(&content).map_err(|reason| KeyError::Invalid {
            path: path.to_owned(),
            reason,
        })
    }

    /// Parses a key file's content (see [`load`](Self::load)).
    pub fn parse(content: &[u8]) -> Result<Self, &'static str> {
        if let Ok(raw) = <[u8; 32]>::try_from(content) {
            return Ok(Self(raw));
        }
        let text =
            std::str::from_utf8(content).map_err(|_| "neither 32 raw bytes nor UTF-8 text")?;
        let trimmed = text.trim();
        if trimmed.len() == 64 && trimmed.bytes().all(|b| b.is_ascii_hexdigit()) {
            let mut key = [0u8; 32];
            for (i, k) in key.iter_mut().enumerate() {
                *k = u8::from_str_radix(&trimmed[2 * i..2 * i + 2], 16)
                    .map_err(|_| "bad hexadecimal digit")?;
            }
            return Ok(Self(key));
        }
        let passphrase = text.strip_suffix('\n').unwrap_or(text);
        let passphrase = passphrase.strip_suffix('\r').unwrap_or(passphrase);
        if passphrase.is_empty() {
            return Err("empty key file");
        }
        Ok(Self::from_passphrase(passphrase))
    }
}

#[cfg(unix)]
fn check_permissions(path: &Path, meta: &std::fs::Metadata) -> Result<(), KeyError> {
    use std::os::unix::fs::PermissionsExt;
    let mode = meta.permissions().mode() & 0o7777;
    if mode & 0o077 != 0 {
        return Err(KeyError::Permissions {
            path: path.to_owned(),
            mode,
        });
    }
    Ok(())
}

#[cfg(not(unix))]
fn check_permissions(_path: &Path, _meta: &std::fs::Metadata) -> Result<(), KeyError> {
    Ok(())
}

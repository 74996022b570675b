//! A private `XDG_RUNTIME_DIR` for headless machines, where it is often not set (servers,
//! containers, CI). Mesa's Vulkan drivers look for a Wayland display whenever a Vulkan instance
//! starts, and without the variable libwayland prints "error: XDG_RUNTIME_DIR is invalid or not
//! set in the environment." each time: no error, but a headless render's first lines read as if
//! it failed.

/// Points `XDG_RUNTIME_DIR` at a private folder (mode 700) of this user's under the temporary
/// folder, made if missing, where the variable is not set or not an absolute path (what
/// libwayland calls invalid); leaves it alone where it is one, or where no such folder can be
/// made (one of the same name with other owners or permissions is not used). Linux only;
/// elsewhere it does nothing.
///
/// # Safety
///
/// It sets an environment variable, which races with any other thread reading or writing the
/// environment: call it before other threads start, first thing in `main`.
pub unsafe fn set_runtime_dir_if_missing() {
    #[cfg(target_os = "linux")]
    if !std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_absolute())
        && let Some(dir) = user_id().and_then(|uid| private_dir(&std::env::temp_dir(), uid).ok())
        && dir.is_absolute()
    {
        // SAFETY: the caller promises that no other thread touches the environment.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir) };
    }
}

/// This process's user id: the owner of `/proc/self`.
#[cfg(target_os = "linux")]
fn user_id() -> Option<u32> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").ok().map(|m| m.uid())
}

/// The folder `worley-runtime-<uid>` in `base`, made with mode 700 if missing; an error if it
/// is not a folder of `uid`'s with mode 700 (someone else's, or opened to others).
#[cfg(target_os = "linux")]
fn private_dir(base: &std::path::Path, uid: u32) -> std::io::Result<std::path::PathBuf> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let dir = base.join(format!("worley-runtime-{uid}"));
    match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => return Err(e),
        _ => {}
    }
    // Not followed through a link: the folder itself must be private.
    let meta = std::fs::symlink_metadata(&dir)?;
    if meta.is_dir() && meta.uid() == uid && meta.permissions().mode() & 0o777 == 0o700 {
        Ok(dir)
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            format!("{} is not a private folder of user {uid}", dir.display()),
        ))
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn the_runtime_dir_is_made_private_reused_and_refused_when_opened_to_others() {
        let base = std::env::temp_dir().join(format!("worley-runtime-test-{}", std::process::id()));
        std::fs::create_dir_all(&base).unwrap();
        let uid = user_id().expect("a user id on Linux");
        let dir = private_dir(&base, uid).unwrap();
        assert_eq!(dir, base.join(format!("worley-runtime-{uid}")));
        assert_eq!(std::fs::metadata(&dir).unwrap().permissions().mode() & 0o777, 0o700);
        assert_eq!(private_dir(&base, uid).unwrap(), dir, "made once, then reused");
        assert!(private_dir(&base, uid.wrapping_add(1)).is_err(), "a folder named for another user");
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        assert!(private_dir(&base, uid).is_err(), "a folder others can read is refused");
        std::fs::remove_dir_all(&base).unwrap();
    }
}

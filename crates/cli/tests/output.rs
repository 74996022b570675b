//! The file writers of `worley_cli::output`, which the CLI and the viewer share, as a library.

use std::ffi::OsStr;
use std::path::Path;

use worley_cli::output::FramePattern;

#[test]
fn a_frame_pattern_numbers_every_frame_and_keeps_other_bytes() {
    assert_eq!(FramePattern::new(Path::new("out/frame.png")), None);
    let p = FramePattern::new(Path::new("{frame}/f_{frame}.png")).unwrap();
    assert_eq!(p.at(7), Path::new("0007/f_0007.png"));
    assert_eq!(p.at(12345), Path::new("12345/f_12345.png"));
    assert_eq!(FramePattern::new(Path::new("{frame}")).unwrap().at(0), Path::new("0000"));
    // An unfinished `{frame` is kept as it is.
    assert_eq!(FramePattern::new(Path::new("a{frame_{frame}")).unwrap().at(1), Path::new("a{frame_0001"));
    use std::os::unix::ffi::OsStrExt;
    let p = FramePattern::new(Path::new(OsStr::from_bytes(b"caf\xe9_{frame}.png"))).unwrap();
    assert_eq!(p.at(3).as_os_str().as_bytes(), b"caf\xe9_0003.png");
}

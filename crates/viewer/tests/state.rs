//! The state file: round trips, old files load, bad entries are dropped.

use worley_viewer::ViewerState;

#[test]
fn state_round_trips_through_its_file() {
    let dir = crate::scratch("state_round_trip");
    let path = dir.join("nested").join("viewer.toml");
    let stone = worley_materials::get("stone").unwrap();
    let mut values = stone.defaults();
    worley_materials::set(stone, &mut values, "zoom", "3.5").unwrap();
    worley_materials::set(stone, &mut values, "sphere", "true").unwrap();
    let mut state =
        ViewerState { material: "stone".into(), playing: false, speed: 0.5, ..Default::default() };
    state.remember(stone, &values);
    state.save(&path).unwrap();
    let back = ViewerState::load(&path).unwrap();
    assert_eq!(back, state);
    assert_eq!(back.values(stone), values);
    assert!(
        !dir.join("nested").read_dir().unwrap().any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(".part"))
    );
}

#[test]
fn an_old_or_hand_edited_state_still_loads() {
    let dir = crate::scratch("state_old");
    let path = dir.join("viewer.toml");
    // An older viewer wrote fewer fields; someone edited a value out of range and a parameter
    // that no longer exists.
    std::fs::write(&path, "material = \"cells\"\n[params.cells]\nzoom = 2.0\njitter = 9.0\ngone = 1.0\n")
        .unwrap();
    let state = ViewerState::load(&path).unwrap();
    let defaults = ViewerState::default();
    assert_eq!(state.material, "cells");
    assert_eq!(
        (state.playing, state.speed, state.image_size),
        (defaults.playing, defaults.speed, defaults.image_size)
    );
    let cells = worley_materials::get("cells").unwrap();
    let values = state.values(cells);
    assert_eq!(values.get("zoom").unwrap(), &[2.0f32.to_bits()]);
    assert_eq!(values.get("jitter"), cells.defaults().get("jitter"), "out of range: dropped");
    assert_eq!(ViewerState::load(&dir.join("missing.toml")).unwrap(), defaults);
    std::fs::write(&path, "material = [").unwrap();
    let err = ViewerState::load(&path).unwrap_err().to_string();
    assert!(err.contains("line 1"), "{err}");
}

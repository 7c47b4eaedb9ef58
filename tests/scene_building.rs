//! The building as blocks (lib/scene/building.rs, issue 23): the stepped roof's expansion, the
//! mesh it gives (Case 1's, unchanged), and each rule a block can break, named by its index.

use snowdrift::scene::building::{Block, Building, Leeward};
use snowdrift::scene::Scene;
use std::path::Path;

fn case1() -> Scene {
    Scene::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml"))
        .unwrap()
        .scene
}

fn block(x0: f64, x1: f64, base: f64, height: f64) -> Block {
    Block {
        x0_m: x0,
        x1_m: x1,
        base_m: base,
        height_m: height,
        snow: false,
        snow_depth_m: None,
    }
}

#[test]
fn the_stepped_roof_is_two_blocks_and_keeps_case_1s_mesh() {
    let s = case1();
    let b = s.geometry.building();
    assert_eq!(
        b.blocks,
        vec![
            Block {
                snow: true,
                ..block(8.0, 10.7, 0.0, 0.9)
            },
            block(10.7, 12.5, 0.0, 1.8),
        ]
    );
    assert_eq!(b.faces_x(), vec![8.0, 10.7, 12.5]);
    assert_eq!(b.levels_z(), vec![0.0, 0.9, 1.8]);
    // The mesh from the blocks: Case 1's 205 x 90 cells, 14,157 of them fluid, as before.
    let g = snowdrift::mesh::build_stepped_roof(&s);
    let fluid = g.solid.iter().filter(|s| !**s).count();
    println!("Case 1 mesh: {} x {}, {fluid} fluid", g.nx(), g.nz());
    assert_eq!((g.nx(), g.nz(), fluid), (205, 90, 14_157));
}

#[test]
fn each_block_rule_refuses_by_index() {
    let check = |blocks: Vec<Block>| Building { blocks }.check(31.0, 10.0, 0.01);
    // A three-level roof, a parapet of 0.05 m and a canopy resting on a block: all fine.
    assert!(check(vec![
        Block {
            snow: true,
            ..block(8.0, 10.0, 0.0, 0.9)
        },
        block(10.0, 11.0, 0.0, 1.8),
        block(11.0, 12.0, 0.0, 2.7),
        block(12.0, 12.05, 2.7, 3.0),
        block(7.0, 8.0, 0.6, 0.7),
    ])
    .is_ok());
    let refused = |blocks: Vec<Block>, index: usize, words: &str| {
        let e = check(blocks).unwrap_err();
        println!("{e}");
        assert_eq!(e.index, index, "{e}");
        assert!(e.to_string().contains(words), "{e}");
        assert!(e
            .to_string()
            .starts_with(&format!("geometry.block[{index}]")));
    };
    refused(
        vec![block(8.0, 10.0, 0.0, 0.9), block(9.5, 11.0, 0.0, 1.8)],
        0,
        "overlaps geometry.block[1] by 0.5000 m",
    );
    refused(
        vec![block(8.0, 10.0, 0.0, 0.9), block(10.005, 11.0, 0.0, 1.8)],
        0,
        "a gap of 0.0050 m along the wind",
    );
    refused(
        vec![block(8.0, 10.0, 0.0, 0.9), block(9.0, 9.5, 0.905, 1.2)],
        0,
        "a gap of 0.0050 m in height",
    );
    refused(
        vec![block(8.0, 8.015, 0.0, 0.9)],
        0,
        "thinner than two of mesh.min_cell_m",
    );
    refused(vec![block(30.5, 31.5, 0.0, 0.9)], 0, "leaves the domain");
    // A parapet ending 5 mm short of its roof's edge leaves faces 5 mm apart.
    refused(
        vec![
            Block {
                snow: true,
                ..block(8.0, 10.0, 0.0, 0.9)
            },
            block(9.9, 9.995, 0.9, 1.2),
        ],
        0,
        "are 0.0050 m apart, under one mesh.min_cell_m",
    );
    refused(vec![block(8.0, 9.0, 0.9, 0.9)], 0, "0 <= base < height");
    refused(
        vec![block(8.0, 9.0, 0.0, 0.9), block(9.0, 8.5, 0.0, 0.9)],
        1,
        "x0 < x1",
    );
    assert!(check(vec![]).unwrap_err().rule.contains("no block"));
}

#[test]
fn a_stepped_roof_too_short_for_the_mesh_is_refused_naming_its_key() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml"),
    )
    .unwrap()
    .replace("higher_roof_length_m = 1.8", "higher_roof_length_m = 0.015");
    let e = Scene::parse(&text, Path::new("short.toml"))
        .unwrap_err()
        .to_string();
    println!("{e}");
    assert!(
        e.contains("geometry.higher_roof_length_m")
            && e.contains("geometry.block[1]")
            && e.contains("thinner than two of mesh.min_cell_m"),
        "{e}"
    );
}

/// Case 1's scene with its five stepped-roof keys replaced by `blocks`.
fn case1_with_blocks(blocks: &str) -> String {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml"),
    )
    .unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !(l.starts_with("lower_roof_") || l.starts_with("higher_roof_")))
        .collect();
    format!("{}\n{blocks}", kept.join("\n"))
}

const CASE1_BLOCKS: &str = "
[[geometry.block]]
x0_m = 8.0
x1_m = 10.7
height_m = 0.9
snow = true

[[geometry.block]]
x0_m = 10.7
x1_m = 12.5
height_m = 1.8
";

#[test]
fn case_1_as_blocks_is_the_stepped_roof() {
    let stepped = case1();
    let blocks = Scene::parse(&case1_with_blocks(CASE1_BLOCKS), Path::new("blocks.toml")).unwrap();
    assert_eq!(blocks.geometry.building(), stepped.geometry.building());
    // The same roof; the stepped keys keep their lengths exactly (2.7 m, not 10.7 - 8.0).
    let (a, b) = (blocks.geometry.drift_roof(), stepped.geometry.drift_roof());
    assert_eq!(b.length_m, 2.7);
    assert!((a.length_m - b.length_m).abs() < 1e-12);
    assert_eq!(
        (a.x0_m, a.x1_m, a.z_m, a.ceiling_m),
        (b.x0_m, b.x1_m, b.z_m, 1.8)
    );
    let (ga, gb) = (
        snowdrift::mesh::build_stepped_roof(&stepped),
        snowdrift::mesh::build_stepped_roof(&blocks),
    );
    assert_eq!((ga.xf, ga.zf, ga.solid), (gb.xf, gb.zf, gb.solid));
    // The stepped keys write as before (old checkpoints keep their fingerprint), blocks as blocks.
    let written = toml::to_string(&stepped).unwrap();
    assert!(written.contains("lower_roof_x_m = 8.0") && !written.contains("block"));
    let written = toml::to_string(&blocks).unwrap();
    assert!(written.contains("[[geometry.block]]") && !written.contains("lower_roof"));
}

#[test]
fn roof_surfaces_know_the_step_and_the_parapet() {
    let b = |x0: f64, x1: f64, base: f64, h: f64, snow: bool| Block {
        snow,
        ..block(x0, x1, base, h)
    };
    // Three levels rising with the wind, snow on the two lower.
    let three = Building {
        blocks: vec![
            b(8.0, 10.0, 0.0, 0.9, true),
            b(10.0, 11.5, 0.0, 1.8, true),
            b(11.5, 13.0, 0.0, 2.7, false),
        ],
    };
    let r = three.roof_surfaces();
    assert_eq!(r.len(), 3);
    assert_eq!(
        r[0].leeward,
        Leeward::Step {
            height_m: 0.9,
            upper_length_m: 1.5
        }
    );
    assert!((r[1].z_m - 1.8).abs() < 1e-15 && r[1].snow);
    assert_eq!(r[2].leeward, Leeward::Edge);
    assert_eq!(three.snow_surfaces().len(), 2);
    assert_eq!(three.snow_surfaces()[0].x1_m, 10.0);
    // A parapet 0.1 m wide and 0.3 m tall on the leeward end of a 3 m roof: the roof is what
    // the parapet leaves, and the parapet's own top is a bare surface.
    let parapet = Building {
        blocks: vec![b(8.0, 11.0, 0.0, 0.9, true), b(10.9, 11.0, 0.9, 1.2, false)],
    };
    let r = parapet.roof_surfaces();
    assert_eq!(r.len(), 2, "{r:?}");
    assert_eq!((r[0].x0_m, r[0].x1_m), (8.0, 10.9));
    match r[0].leeward {
        Leeward::Parapet { height_m, width_m } => {
            assert!((height_m - 0.3).abs() < 1e-12 && (width_m - 0.1).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    assert_eq!((r[1].x0_m, r[1].z_m, r[1].snow), (10.9, 1.2, false));
    assert_eq!(parapet.windward_block().x0_m, 8.0);
    // The bed of each roof lies below the top of what rises at its end; past an open edge
    // nothing bounds it (a single flat roof, the top of a building).
    assert_eq!((r[0].ceiling_m, r[1].ceiling_m), (1.2, f64::INFINITY));
    let flat = Building {
        blocks: vec![b(8.0, 11.0, 0.0, 0.9, true)],
    };
    assert_eq!(flat.roof_surfaces()[0].ceiling_m, f64::INFINITY);
    // A wall of two stacked blocks is as tall as both; a block that only meets the roof's
    // corner at roof level is a step, not a parapet.
    let stacked = Building {
        blocks: vec![
            b(8.0, 10.0, 0.0, 0.9, true),
            b(10.0, 11.0, 0.0, 1.35, false),
            b(10.0, 11.0, 1.35, 1.8, false),
        ],
    };
    let s = stacked.roof_surfaces()[0];
    assert_eq!(s.ceiling_m, 1.8);
    assert!(matches!(s.leeward, Leeward::Step { height_m, .. } if (height_m - 0.9).abs() < 1e-12));
    let corner = Building {
        blocks: vec![b(8.0, 10.0, 0.0, 0.9, true), b(10.0, 11.0, 0.9, 1.2, false)],
    };
    assert!(matches!(
        corner.roof_surfaces()[0].leeward,
        Leeward::Step { .. }
    ));
}

#[test]
fn block_scenes_are_refused_by_the_block_and_its_rule() {
    let refused = |blocks: &str, words: &[&str]| {
        let e = Scene::parse(&case1_with_blocks(blocks), Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        println!("{e}");
        for w in words {
            assert!(e.contains(w), "{w}: {e}");
        }
        assert!(e.contains("bad.toml"), "{e}");
    };
    let two = |second: &str| format!("{CASE1_BLOCKS}\n[[geometry.block]]\n{second}\n");
    refused(
        &two("x0_m = 12.0\nx1_m = 13.0\nheight_m = 1.0"),
        &[
            "geometry.block[1]",
            "overlaps geometry.block[2]",
            "x0_m = 10.7",
        ],
    );
    refused(
        &two("x0_m = 12.5\nx1_m = 12.515\nheight_m = 2.0"),
        &["geometry.block[2]", "thinner than two of mesh.min_cell_m"],
    );
    refused(
        &two("x0_m = 12.5\nx1_m = 13.0\nheight_m = 1.0\nsnow_depth_m = 0.1"),
        &[
            "geometry.block[2]",
            "snow_depth_m = 0.1 m on a block without snow = true",
        ],
    );
    // A block resting on the whole of the higher roof's top: snow there is on no roof.
    refused(
        &format!(
            "{}\n[[geometry.block]]\nx0_m = 10.7\nx1_m = 12.5\nbase_m = 1.8\nheight_m = 2.0\n",
            CASE1_BLOCKS.replace("height_m = 1.8", "height_m = 1.8\nsnow = true")
        ),
        &["geometry.block[1]", "not a roof"],
    );
    refused(
        &CASE1_BLOCKS.replace("snow = true", ""),
        &["geometry.block[0]", "no block has snow = true"],
    );
    // A bed deeper than the parapet it lies against.
    refused(
        "[[geometry.block]]\nx0_m = 8.0\nx1_m = 11.0\nheight_m = 0.9\nsnow = true\nsnow_depth_m = 0.35\n\
         [[geometry.block]]\nx0_m = 10.9\nx1_m = 11.0\nbase_m = 0.9\nheight_m = 1.2\n",
        &["geometry.block[0].snow_depth_m", "0.35", "below the 0.3000 m"],
    );
    // Blocks and the stepped keys together, or neither.
    let both = case1_with_blocks(CASE1_BLOCKS)
        .replace("[geometry]\n", "[geometry]\nlower_roof_x_m = 8.0\n");
    let e = Scene::parse(&both, Path::new("both.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("both") && e.contains("geometry.lower_roof_x_m"),
        "{e}"
    );
    let e = Scene::parse(&case1_with_blocks(""), Path::new("none.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("lacks the stepped-roof keys"), "{e}");
}

#[test]
fn a_misspelt_block_key_names_the_array_of_tables() {
    let e = Scene::parse(
        &case1_with_blocks(&CASE1_BLOCKS.replace("x1_m = 12.5", "x1 = 12.5")),
        Path::new("typo.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("table [[geometry.block]]") && e.contains("unknown key `x1`"),
        "{e}"
    );
}

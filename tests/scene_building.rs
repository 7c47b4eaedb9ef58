//! The building as blocks (lib/scene/building.rs, issue 23): the stepped roof's expansion, the
//! mesh it gives (Case 1's, unchanged), and each rule a block can break, named by its index.

use snowdrift::scene::building::{Block, Building};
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
        block(8.0, 10.0, 0.0, 0.9),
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

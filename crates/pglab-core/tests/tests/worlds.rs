//! The gallery of built-in worlds and the compact world code of links.

use crate::util::random_world;
use pglab_core::settings::gallery;
use pglab_core::settings::gallery::BUILTIN_WORLDS;
use pglab_core::world::code::{decode, encode};
use pglab_core::{optimal_return, Cell, Recipe, Simulation, World, WorldSpec};

/// `spec` with its walls and swapped cells in row-major order (the code's order).
fn canonical(mut spec: WorldSpec) -> WorldSpec {
    spec.walls.sort_by_key(|c| (c.row, c.col));
    spec.swapped.sort_by_key(|c| (c.row, c.col));
    spec
}

/// Moves from `from` to the nearest cell satisfying `goal`, by breadth-first search over the
/// spec's grid (walls block, a move off the grid stays), written here apart from the core.
fn shortest_moves(spec: &WorldSpec, from: Cell, goal: impl Fn(Cell) -> bool) -> usize {
    let wall = |c: Cell| spec.walls.contains(&c);
    let mut dist = vec![usize::MAX; spec.rows * spec.cols];
    let mut queue = std::collections::VecDeque::from([from]);
    dist[from.row * spec.cols + from.col] = 0;
    while let Some(c) = queue.pop_front() {
        let d = dist[c.row * spec.cols + c.col];
        if goal(c) {
            return d;
        }
        let nbrs = [
            (c.row.wrapping_sub(1), c.col),
            (c.row + 1, c.col),
            (c.row, c.col.wrapping_sub(1)),
            (c.row, c.col + 1),
        ];
        for (r, k) in nbrs {
            let n = Cell::new(r, k);
            if r < spec.rows && k < spec.cols && !wall(n) && dist[r * spec.cols + k] == usize::MAX {
                dist[r * spec.cols + k] = d + 1;
                queue.push_back(n);
            }
        }
    }
    usize::MAX
}

#[test]
fn every_built_in_world_is_valid_and_named_back() {
    for (name, _) in BUILTIN_WORLDS {
        let spec = WorldSpec::builtin(name).unwrap();
        World::new(spec.clone()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(spec.builtin_name(), Some(name));
    }
    // A changed world is no longer the built-in one.
    let mut field = gallery::field();
    field.walls.push(Cell::new(0, 0));
    assert_eq!(field.builtin_name(), None);
}

#[test]
fn the_gallery_worlds_have_the_optimal_returns_of_their_shortest_paths() {
    // The cliff: the best path hugs the cliff's edge, 13 moves at -1 (the goal pays 0).
    let cliff = gallery::cliff();
    let goal = |c: Cell| (c.row, c.col) == (3, 11);
    let cliffs: Vec<Cell> = (1..11).map(|c| Cell::new(3, c)).collect();
    let mut fenced = cliff.clone();
    fenced.walls.extend(cliffs.iter().copied());
    let d = shortest_moves(&fenced, cliff.start, goal);
    assert_eq!(d, 13);
    let j = optimal_return(&World::new(cliff).unwrap());
    assert!((j - -(d as f64)).abs() < 1e-9, "cliff J* {j}");
    // Four rooms: gamma^(d - 1) for the goal's +1 reached in d moves, through the doorways.
    let rooms = gallery::four_rooms();
    let d = shortest_moves(&rooms, rooms.start, |c| (c.row, c.col) == (10, 10));
    assert_eq!(d, 20);
    let j = optimal_return(&World::new(rooms).unwrap());
    assert!(
        (j - 0.99f64.powi(d as i32 - 1)).abs() < 1e-12,
        "four rooms J* {j}"
    );
    // The maze: a perfect maze, so the goal is reachable and every open cell is a room or
    // a passage; its optimal return is positive (the goal outweighs the move costs).
    let maze = gallery::gallery_maze();
    assert_eq!((maze.rows, maze.cols), (20, 20));
    let d = shortest_moves(&maze, maze.start, |c| (c.row, c.col) == (18, 18));
    assert!(
        (36..usize::MAX).contains(&d),
        "the far room is {d} moves away"
    );
    assert!(optimal_return(&World::new(maze).unwrap()) > 0.0);
}

#[test]
fn a_world_code_reads_back_as_the_same_world() {
    for seed in 0..40 {
        let mut spec = random_world(seed).spec().clone();
        // Names a link must carry whatever they hold.
        spec.terminals[0].name = format!("g\u{f6}al_~,{seed}");
        let code = encode(&spec);
        assert!(
            code.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"_~,.-".contains(&b)),
            "{code}"
        );
        assert_eq!(
            decode(&code).unwrap(),
            canonical(spec.clone()),
            "seed {seed}: {code}"
        );
    }
    for (name, _) in BUILTIN_WORLDS {
        let spec = WorldSpec::builtin(name).unwrap();
        assert_eq!(decode(&encode(&spec)).unwrap(), canonical(spec));
    }
    // The format as docs/links.md (World codes) and the module documentation write it.
    assert_eq!(
        encode(&WorldSpec::classic()),
        "W1_5x5_4,0_0.9_0_0,4,1,676f616c~1,3,-1,74726170__"
    );
}

#[test]
fn a_link_to_a_100_by_100_maze_stays_under_2000_characters_and_replays_its_run() {
    let spec = gallery::maze(100, 7);
    assert!(spec.walls.len() > 4000, "{} walls", spec.walls.len());
    let mut recipe = Recipe::fresh(None);
    recipe.world = spec.clone();
    recipe.steps = 2;
    let query = recipe.to_query();
    // docs/links.md says "1,800": the bitmap alone is 1,667 characters.
    assert!(
        (1667..1800).contains(&query.len()),
        "{} characters",
        query.len()
    );
    let read = Recipe::from_query(&query, &[], 10);
    assert_eq!(read.notices, Vec::<String>::new());
    let back = read.recipe.unwrap();
    assert_eq!(back.world, canonical(spec));
    let a = Simulation::from_recipe(&recipe).unwrap();
    let b = Simulation::from_recipe(&back).unwrap();
    let bits = |s: &Simulation| s.theta().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    assert!(a.theta().iter().any(|&x| x != 0.0));
}

#[test]
fn a_broken_world_code_is_ignored_with_a_notice_naming_the_part() {
    let good = encode(&gallery::four_rooms());
    // W1, size, start, gamma, step reward, terminals, walls, swapped.
    let with_walls = |walls: &str| {
        let mut f: Vec<&str> = good.split('_').collect();
        f[6] = walls;
        f.join("_")
    };
    let bitmap = good.split('_').nth(6).unwrap().to_string();
    let cases = [
        ("W1_5x5".to_string(), "fields"),
        (good.replacen("11x11", "11by11", 1), "size"),
        (good.replacen("_0,0_", "_0;0_", 1), "start"),
        (good.replacen("_0.99_", "_x_", 1), "gamma"),
        (good.replacen(",676f616c", ",676f616", 1), "terminal name"),
        (with_walls(&bitmap[1..]), "wall bitmap"),
        (with_walls(&format!("!{}", &bitmap[1..])), "wall bitmap"),
        (good.clone() + "99,99", "swapped"),
        (good.clone() + "9", "swapped cell"),
    ];
    for (code, part) in cases {
        let read = Recipe::from_query(&format!("world={code}&steps=1"), &[], 10);
        assert_eq!(read.notices.len(), 1, "{code}: {:?}", read.notices);
        let notice = &read.notices[0];
        assert!(
            notice.contains("world") && notice.contains(part),
            "{code}: {notice}"
        );
        // The world stays the default one.
        assert_eq!(read.recipe.unwrap().world, WorldSpec::classic());
    }
}

use super::*;

fn north() -> HollandMaze {
    HollandMaze::new(
        MazeConfig {
            random_start_heading: false,
            ..MazeConfig::default()
        },
        0,
    )
    .unwrap()
}

fn drive(env: &mut HollandMaze, actions: &[Action]) -> Vec<(Percept, f64, bool)> {
    actions
        .iter()
        .map(|a| {
            let s = env.step(a.index()).unwrap();
            (
                Percept::from_index(s.observation.discrete().unwrap()).unwrap(),
                s.reward,
                s.terminated,
            )
        })
        .collect()
}

#[test]
fn the_route_to_p_is_nine_steps_from_s_facing_north() {
    use Action::*;
    use Percept::*;
    let mut env = north();
    assert_eq!(env.reset(), Observation::Discrete(Corridor.index()));
    let trace = drive(
        &mut env,
        &[Ahead, Right, Ahead, Left, Ahead, Ahead, Left, Ahead, Ahead],
    );
    let percepts: Vec<Percept> = trace.iter().map(|t| t.0).collect();
    assert_eq!(
        percepts,
        [
            WallAhead,
            WallPort,
            CornerStarboard,
            WallStarboard,
            Corridor,
            WallAhead,
            WallStarboard,
            Corridor,
            Trap
        ]
    );
    assert_eq!(trace.last().map(|t| (t.1, t.2)), Some((1.0, true)));
    assert!(trace[..8].iter().all(|t| t.1 == 0.0 && !t.2));
    assert!(matches!(env.step(0), Err(EnvError::EpisodeOver { .. })));
}

#[test]
fn shortest_routes_are_nine_to_eleven_steps_by_start_heading() {
    let maze = Maze::maze_1();
    let steps: Vec<_> = Heading::ALL
        .iter()
        .map(|h| shortest_steps(&maze, *h, DEFAULT_TIMEOUT_TICKS))
        .collect();
    // North: straight up; east / west: one turn first; south: two.
    assert_eq!(steps, [Some(9), Some(10), Some(11), Some(10)]);
}

#[test]
fn wrong_turns_end_at_the_negative_sites() {
    use Action::*;
    let mut env = north();
    env.reset();
    // Left at the first junction: along to N1.
    let trace = drive(&mut env, &[Ahead, Left, Ahead, Ahead]);
    assert_eq!(trace.last().map(|t| (t.1, t.2)), Some((-1.0, true)));
    // Right at the second: N2.
    env.reset();
    let trace = drive(
        &mut env,
        &[Ahead, Right, Ahead, Left, Ahead, Ahead, Right, Ahead, Ahead],
    );
    assert_eq!(trace.last().map(|t| (t.1, t.2)), Some((-1.0, true)));
    // Without end_at_negative the robot is put back at S and the episode goes on.
    let config = MazeConfig {
        end_at_negative: false,
        random_start_heading: false,
        ..MazeConfig::default()
    };
    let mut env = HollandMaze::new(config, 3).unwrap();
    env.reset();
    let trace = drive(&mut env, &[Ahead, Left, Ahead, Ahead]);
    assert_eq!(trace.last().map(|t| (t.1, t.2)), Some((-1.0, false)));
    assert_eq!((env.pose().col, env.pose().row), env.maze().start());
}

#[test]
fn blocked_times_out_in_place_stop_lets_the_pilot_drive_and_turns_last_until_the_percept_changes() {
    let maze = Maze::maze_1();
    let s = Pose {
        col: 4,
        row: 7,
        heading: Heading::South,
    };
    assert_eq!(HollandMaze::sustain(&maze, s, Action::Ahead, 5), s);
    // STOP in the dead end (TRAP): the pilot turns right, to west (CORNER_PORT).
    assert_eq!(HollandMaze::pilot(&maze, s), Action::Right);
    assert_eq!(
        HollandMaze::sustain(&maze, s, Action::Stop, 5).heading,
        Heading::West
    );
    // STOP in the alley: the pilot drives on as AHEAD would; at a T it turns right.
    let n = Pose {
        heading: Heading::North,
        ..s
    };
    assert_eq!(
        HollandMaze::sustain(&maze, n, Action::Stop, 5),
        HollandMaze::sustain(&maze, n, Action::Ahead, 5)
    );
    assert_eq!(
        HollandMaze::pilot(
            &maze,
            Pose {
                col: 4,
                row: 4,
                heading: Heading::North
            }
        ),
        Action::Right
    );
    assert_eq!(
        HollandMaze::pilot(
            &maze,
            Pose {
                col: 4,
                row: 7,
                heading: Heading::East
            }
        ),
        Action::Left
    );
    // Facing south in the dead end (TRAP), a left turn stops after one quarter (now CORNER_STARBOARD).
    assert_eq!(
        HollandMaze::sustain(&maze, s, Action::Left, 5).heading,
        Heading::East
    );
    // AHEAD runs the whole alley from S to the junction in one step.
    assert_eq!(
        HollandMaze::sustain(&maze, n, Action::Ahead, 5),
        Pose {
            col: 4,
            row: 4,
            heading: Heading::North
        }
    );
    // A time-out of one tick cuts it after one cell.
    assert_eq!(
        HollandMaze::sustain(&maze, n, Action::Ahead, 1),
        Pose {
            col: 4,
            row: 6,
            heading: Heading::North
        }
    );
}

#[test]
fn the_step_cap_truncates_bad_input_is_an_error_and_a_seed_repeats() {
    let mut env = HollandMaze::new(
        MazeConfig {
            step_cap: 3,
            ..MazeConfig::default()
        },
        1,
    )
    .unwrap();
    assert!(
        matches!(env.step(0), Err(EnvError::EpisodeOver { .. })),
        "a step before the first reset"
    );
    env.reset();
    assert!(matches!(
        env.step(4),
        Err(EnvError::BadAction { action: 4, .. })
    ));
    // Facing south in the dead end, AHEAD stalls against the wall until the cap.
    env.reset_facing(Heading::South);
    let last = (0..3)
        .map(|_| env.step(Action::Ahead.index()).unwrap())
        .last()
        .unwrap();
    assert!(last.truncated && !last.terminated);
    assert!(
        HollandMaze::new(
            MazeConfig {
                timeout_ticks: 0,
                ..MazeConfig::default()
            },
            0
        )
        .is_err()
    );
    assert!(
        HollandMaze::new(
            MazeConfig {
                step_cap: 0,
                ..MazeConfig::default()
            },
            0
        )
        .is_err()
    );
    assert!(
        HollandMaze::new(
            MazeConfig {
                positive_reward: f64::NAN,
                ..MazeConfig::default()
            },
            0
        )
        .is_err()
    );
    let headings = |seed| {
        let mut env = HollandMaze::new(MazeConfig::default(), seed).unwrap();
        (0..32)
            .map(|_| {
                env.reset();
                env.pose().heading
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(headings(9), headings(9));
    // All four start headings occur.
    assert_eq!(
        headings(9)
            .iter()
            .collect::<std::collections::HashSet<_>>()
            .len(),
        Heading::ALL.len()
    );
}

#[test]
fn the_config_reads_from_toml_and_rejects_unknown_keys() {
    let c: MazeConfig = serde_json::from_value(serde_json::json!({"step_cap": 50})).unwrap();
    assert_eq!(c.step_cap, 50);
    assert_eq!(c.timeout_ticks, DEFAULT_TIMEOUT_TICKS);
    assert!(serde_json::from_value::<MazeConfig>(serde_json::json!({"stepcap": 50})).is_err());
}

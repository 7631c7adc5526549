//! The Lua playbook: selection by applicability and priority, parameters from Lua tables, and
//! every kind of broken play reported with file and line while the last good play goes on.

use std::path::PathBuf;

use crate::support::{AtParams, FakeSpec, NoParams};
use engine::geometry::Vec2;
use engine::playbook::PlayError;

type Playbook = engine::playbook::Playbook<FakeSpec>;
use engine::world::{Ball, GameState, TeamColor, World};

fn world(command: i8, ball_x: f64) -> World {
    world_of(TeamColor::Yellow, command, ball_x)
}

fn world_of(color: TeamColor, command: i8, ball_x: f64) -> World {
    World {
        time: 1.0,
        frame_number: 100,
        color,
        our_side: -1.0,
        ours: Vec::new(),
        theirs: Vec::new(),
        ball: Some(Ball {
            position: Vec2::new(ball_x, 0.0),
            velocity: Vec2::zeros(),
            seen_at: 1.0,
        }),
        game: GameState {
            command: engine::world::RefereeCommand::from_wire(command).expect("a command"),
            ..GameState::default()
        },
        field: std::sync::Arc::new(engine::world::FieldConfig::division_b()),
        robot: std::sync::Arc::new(vocab::robot::builtin().clone()),
        planned: Vec::new(),
        ball_at_dribbler: None,
    }
}

const DEFENSE: &str = r#"
return {
  name = "defense",
  priority = 5,
  applicable = function(world) return world.game.state == "running" and world.ball.x < 0 end,
  roles = function(world)
    return {
      { role = "goalie" },
      { role = "waiter", params = { at = { x = world.ball.x - 1, y = 0.5, theta = 0 } } },
    }
  end,
}
"#;

const OFFENSE: &str = r#"
return {
  name = "offense",
  applicable = function(world) return world.game.state == "running" end,
  done = function(world) return world.ball.x < -4 end,
  roles = function(world)
    return { { role = "waiter", params = { at = { x = 2, y = -1, theta = 1.5 }, tags = { "a", "b" } } } }
  end,
}
"#;

fn book(sources: &[(&str, &str)]) -> Result<Playbook, PlayError> {
    let sources: Vec<(PathBuf, String)> = sources
        .iter()
        .map(|(path, text)| (PathBuf::from(path), text.to_string()))
        .collect();
    Playbook::from_sources(&sources)
}

#[test]
fn the_applicable_play_of_highest_priority_gives_its_roles() {
    let mut playbook = book(&[
        ("plays/defense.lua", DEFENSE),
        ("plays/offense.lua", OFFENSE),
    ])
    .expect("loads");
    assert_eq!(playbook.play_names(), vec!["defense", "offense"]);
    // Ball in our half: defense (priority 5) beats offense.
    let (name, roles) = playbook.select(&world(3, -1.0)).expect("selects");
    assert_eq!(name, "defense");
    assert_eq!(roles.len(), 2);
    assert_eq!(roles[0], FakeSpec::Goalie(NoParams {}));
    assert_eq!(
        roles[1],
        FakeSpec::Waiter(AtParams {
            at: engine::geometry::Pose {
                x: -2.0,
                y: 0.5,
                theta: 0.0
            },
            tags: None,
        })
    );
    // Ball in their half: only offense applies.
    let (name, roles) = playbook.select(&world(3, 1.0)).expect("selects");
    assert_eq!(name, "offense");
    let FakeSpec::Waiter(p) = &roles[0] else {
        panic!("not a waiter: {:?}", roles[0]);
    };
    assert_eq!(p.tags, Some(vec!["a".to_string(), "b".to_string()]));
    assert_eq!(p.at.theta, 1.5);
    // A stopped game: nothing applies.
    assert_eq!(
        playbook.select(&world(1, 1.0)),
        Err(PlayError::NoneApplicable)
    );
}

#[test]
fn a_syntax_error_names_file_and_line() {
    let broken =
        "return {\n  name = 'x',\n  applicable = function(world) return true end\n  roles = 3\n}\n";
    let error = book(&[("plays/broken.lua", broken)])
        .err()
        .expect("syntax error");
    let text = error.to_string();
    assert!(text.contains("plays/broken.lua:4"), "{text}");
    let missing = book(&[("plays/empty.lua", "return { name = 'e' }")])
        .err()
        .expect("no functions");
    assert!(
        missing.to_string().contains("plays/empty.lua")
            && missing.to_string().contains("applicable")
    );
    // A priority that is not an integer is refused, not taken for 0.
    for bad in ["0/0", "1.5", "'high'", "math.huge"] {
        let play = format!(
            "return {{ name = 'p', priority = {bad}, applicable = function() return true end, \
             roles = function() return {{}} end }}"
        );
        let e = book(&[("plays/p.lua", &play)]).err().expect("refused");
        assert!(
            e.to_string().contains("plays/p.lua") && e.to_string().contains("priority"),
            "{bad}: {e}"
        );
    }
    let play = "return { name = 'p', priority = 3.0, applicable = function() return true end, \
                roles = function() return {} end }";
    assert!(book(&[("plays/p.lua", play)]).is_ok());
}

#[test]
fn a_runtime_error_and_an_endless_loop_are_reported_not_fatal() {
    let faulty = r#"
return {
  name = "faulty",
  applicable = function(world) return true end,
  roles = function(world)
    if world.ball.x > 0 then
      local t = nil
      return t.field
    end
    return { { role = "waiter", params = { at = { x = 0, y = 0, theta = 0 } } } }
  end,
}
"#;
    let mut playbook = book(&[("plays/faulty.lua", faulty)]).expect("loads");
    assert!(playbook.select(&world(3, -1.0)).is_ok());
    let error = playbook
        .select(&world(3, 1.0))
        .expect_err("runtime error")
        .to_string();
    assert!(error.contains("plays/faulty.lua:8"), "{error}");
    assert_eq!(playbook.errors(), 1);

    let spinning = r#"
return {
  name = "spin",
  applicable = function(world) while true do end end,
  roles = function(world) return {} end,
}
"#;
    let mut playbook = book(&[("plays/spin.lua", spinning)]).expect("loads");
    playbook.set_instruction_limit(100_000);
    let started = std::time::Instant::now();
    let error = playbook
        .select(&world(3, 0.0))
        .expect_err("limit")
        .to_string();
    assert!(error.contains("instructions in one frame"), "{error}");
    assert!(started.elapsed() < std::time::Duration::from_secs(1));
    // The next frame gets a fresh budget (and fails the same way, without hanging).
    assert!(playbook.select(&world(3, 0.0)).is_err());
}

#[test]
fn an_edited_play_is_reloaded_and_a_broken_edit_keeps_the_old_version() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("offense.lua");
    std::fs::write(&path, OFFENSE).expect("write");
    let mut playbook = Playbook::load_dir(dir.path()).expect("loads");
    assert_eq!(playbook.select(&world(3, 1.0)).expect("selects").1.len(), 1);
    let edited = OFFENSE.replace(
        "return { { role = \"waiter\"",
        "return { { role = \"goalie\" }, { role = \"waiter\"",
    );
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::write(&path, &edited).expect("write");
    let file = std::fs::File::options()
        .write(true)
        .open(&path)
        .expect("open");
    file.set_modified(std::time::SystemTime::now() + std::time::Duration::from_secs(2))
        .expect("mtime");
    assert!(playbook.reload_changed().is_empty());
    assert_eq!(playbook.select(&world(3, 1.0)).expect("selects").1.len(), 2);
    std::fs::write(&path, "return {").expect("write");
    file.set_modified(std::time::SystemTime::now() + std::time::Duration::from_secs(4))
        .expect("mtime");
    let errors = playbook.reload_changed();
    assert_eq!(errors.len(), 1);
    assert!(errors[0].to_string().contains("offense.lua"));
    assert_eq!(
        playbook
            .select(&world(3, 1.0))
            .expect("old version")
            .1
            .len(),
        2
    );
}

#[test]
fn a_play_added_while_running_is_loaded_and_a_deleted_one_removed_each_said_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("offense.lua"), OFFENSE).expect("write");
    let mut playbook = Playbook::load_dir(dir.path()).expect("loads");
    assert_eq!(playbook.play_names(), ["offense"]);
    std::fs::write(dir.path().join("defense.lua"), DEFENSE).expect("write");
    assert!(playbook.reload_changed().is_empty());
    assert_eq!(playbook.play_names(), ["offense", "defense"]);
    // The defense applies (priority 5, ball in our half) now that it is there.
    assert_eq!(
        playbook.select(&world(3, -1.0)).expect("selects").0,
        "defense"
    );
    std::fs::remove_file(dir.path().join("defense.lua")).expect("remove");
    let errors = playbook.reload_changed();
    assert_eq!(errors.len(), 1);
    assert!(errors[0].to_string().contains("deleted"), "{}", errors[0]);
    assert!(playbook.reload_changed().is_empty(), "said once");
    assert_eq!(
        playbook.select(&world(3, -1.0)).expect("selects").0,
        "offense"
    );
    // A broken new file: one error, then quiet until it changes.
    std::fs::write(dir.path().join("broken.lua"), "return {").expect("write");
    assert_eq!(playbook.reload_changed().len(), 1);
    assert!(playbook.reload_changed().is_empty());
    assert_eq!(playbook.play_names(), ["offense"]);
}

#[test]
fn a_misspelt_role_or_parameter_is_refused_naming_the_play_file_and_line() {
    let play = |entry: &str| {
        format!(
            "-- a play\nreturn {{\n  name = \"p\",\n  applicable = function(world) return true end,\n  roles = function(world)\n    return {{ {{ role = \"goalie\" }}, {entry} }}\n  end,\n}}\n"
        )
    };
    for (entry, wanted) in [
        (
            r#"{ role = "waitr", params = { at = { x = 0, y = 0, theta = 0 } } }"#,
            "waitr",
        ),
        (
            r#"{ role = "waiter", params = { att = { x = 0, y = 0, theta = 0 } } }"#,
            "att",
        ),
        (
            r#"{ role = "waiter", params = { at = { x = 0, y = 0 } } }"#,
            "theta",
        ),
        (
            r#"{ role = "waiter", parms = { at = { x = 0, y = 0, theta = 0 } } }"#,
            "parms",
        ),
        (r#"{ role = "goalie", params = { at = 1 } }"#, "at"),
    ] {
        let mut playbook = book(&[("plays/p.lua", &play(entry))]).expect("loads");
        let error = playbook
            .select(&world(3, 0.0))
            .expect_err(entry)
            .to_string();
        assert!(
            error.contains("plays/p.lua:5") && error.contains("entry 2") && error.contains(wanted),
            "{entry}: {error}"
        );
    }
    // nil is an absent option: the waiter without tags.
    let mut playbook = book(&[(
        "plays/p.lua",
        &play(r#"{ role = "waiter", params = { at = { x = 0, y = 0, theta = 0 }, tags = nil } }"#),
    )])
    .expect("loads");
    assert!(playbook.select(&world(3, 0.0)).is_ok());
}

#[test]
fn a_cyclic_table_as_parameters_is_an_error_not_a_crash() {
    let cyclic = r#"
return {
  name = "cyclic",
  applicable = function(world) return true end,
  roles = function(world)
    local at = { x = 0, y = 0, theta = 0 }
    local params = { at = at }
    params.tags = params
    return { { role = "waiter", params = params } }
  end,
}
"#;
    let mut playbook = book(&[("plays/cyclic.lua", cyclic)]).expect("loads");
    let error = playbook
        .select(&world(3, 0.0))
        .expect_err("cyclic")
        .to_string();
    assert!(error.contains("plays/cyclic.lua"), "{error}");
}

#[test]
fn plays_see_every_referee_command_as_the_game_state_of_their_colour() {
    // (wire code, yellow's state, blue's state), as `referee_state.lcm` numbers them.
    let table = [
        (0, "halt", "halt"),
        (1, "stop", "stop"),
        (2, "running", "running"),
        (3, "running", "running"),
        (4, "kickoff_ours", "kickoff_theirs"),
        (5, "kickoff_theirs", "kickoff_ours"),
        (6, "penalty_ours", "penalty_theirs"),
        (7, "penalty_theirs", "penalty_ours"),
        (8, "free_kick_ours", "free_kick_theirs"),
        (9, "free_kick_theirs", "free_kick_ours"),
        (10, "timeout", "timeout"),
        (11, "timeout", "timeout"),
        (12, "ball_placement_ours", "ball_placement_theirs"),
        (13, "ball_placement_theirs", "ball_placement_ours"),
    ];
    let lua = mlua::Lua::new();
    let builder = engine::lua_world::builder(&lua).expect("builder");
    for (code, yellow, blue) in table {
        for (color, wanted) in [(TeamColor::Yellow, yellow), (TeamColor::Blue, blue)] {
            let world = world_of(color, code, 0.0);
            let t = engine::lua_world::world_table(&lua, &builder, &world).expect("table");
            let game: mlua::Table = t.get("game").expect("game");
            assert_eq!(
                game.get::<String>("state").expect("state"),
                wanted,
                "{code} for {color}"
            );
            assert_eq!(game.get::<i64>("command").expect("command"), code as i64);
        }
    }
}

#[test]
fn plays_run_in_a_sandbox_without_files_commands_or_bytecode() {
    let play = |body: &str| {
        format!(
            "local ok = {body}\nreturn {{ name = 'p', applicable = function(w) return true end, roles = function(w) return {{}} end }}\n"
        )
    };
    // Loading refuses what a play must not reach.
    for body in [
        "io.open('/tmp/x', 'w')",
        "os.execute('true')",
        "dofile('/etc/hostname')",
        "loadfile('/etc/hostname')",
        "load('return 1')",
        "string.dump(function() end)",
        "require('os')",
        "package.loadlib('x', 'y')",
        "debug.getinfo(1)",
    ] {
        let e = book(&[("plays/p.lua", &play(body))])
            .err()
            .unwrap_or_else(|| panic!("{body} was allowed"));
        assert!(e.to_string().contains("plays/p.lua"), "{body}: {e}");
    }
    // String work done inside one C call, where the instruction limit cannot stop it: a
    // pattern that would backtrack for hours and a gigabyte string.rep are refused at once.
    for body in [
        "string.find(string.rep('a', 40), string.rep('a*', 40) .. 'b')",
        "('x'):rep(1e9)",
        "string.gsub(string.rep('ab', 2000), '(.-)(.-)(.-)x', '')",
    ] {
        let started = std::time::Instant::now();
        let e = book(&[("plays/p.lua", &play(body))])
            .err()
            .unwrap_or_else(|| panic!("{body} was allowed"));
        assert!(
            e.to_string().contains("could run for hours") || e.to_string().contains("string.rep"),
            "{body}: {e}"
        );
        assert!(
            started.elapsed() < std::time::Duration::from_secs(1),
            "{body}"
        );
    }
    // Everyday string work still works.
    assert!(book(&[(
        "plays/p.lua",
        &play(
            "('kickoff_ours'):find('kick') == 1 and ('a,b'):gsub(',', ';') == 'a;b' or error('x')"
        )
    )])
    .is_ok());
    // A module that requires itself is refused naming the loop, not a stack overflow.
    let looped = book(&[
        ("plays/lib/a.lua", "return require('lib.b')"),
        ("plays/lib/b.lua", "return require('lib.a')"),
        ("plays/p.lua", &play("require('lib.a')")),
    ])
    .err()
    .expect("a loop");
    assert!(looped.to_string().contains("require loop"), "{looped}");
    // A module runs once; its value is shared.
    let shared = book(&[
        ("plays/lib/count.lua", "n = (n or 0) + 1\nreturn { n = n }"),
        (
            "plays/p.lua",
            &play("require('lib.count').n + require('lib.count').n == 2 or error('ran twice')"),
        ),
    ]);
    assert!(shared.is_ok(), "{:?}", shared.err());
}

#[test]
fn deep_huge_or_endless_role_lists_are_refused_not_fatal() {
    let play = |roles: &str| {
        format!(
            "return {{ name = 'p', applicable = function(w) return true end, roles = function(w)\n{roles}\nend }}\n"
        )
    };
    for (roles, wanted) in [
        (
            "local d = {} local c = d for i = 1, 100000 do c.at = {} c = c.at end return { { role = 'waiter', params = d } }",
            "nested",
        ),
        (
            "local t = {} for i = 1, 100000 do t[i] = { role = 'goalie' } end return t",
            "at most 32",
        ),
        (
            "local tags = {} for i = 1, 5000 do tags[i] = 'x' end return { { role = 'waiter', params = { at = { x = 0, y = 0, theta = 0 }, tags = tags } } }",
            "values",
        ),
    ] {
        let mut playbook = book(&[("plays/p.lua", &play(roles))]).expect("loads");
        let e = playbook.select(&world(3, 0.0)).expect_err(wanted).to_string();
        assert!(e.contains(wanted) && e.contains("plays/p.lua"), "{e}");
    }
}

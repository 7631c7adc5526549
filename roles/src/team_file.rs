//! The team file (`configs/team_*.ron`): a team's playbook, move skill, policy, field and robot,
//! its paths relative to the file. The shipped files, the playbook and the policy are built into the
//! program, so a team runs from any working directory: a shipped file's name that is not found
//! on disk is the built-in file, whose playbook and policy are the built-in ones.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use skills::MoveSkill;
use vocab::{FieldConfig, RobotConfig};

use crate::Playbook;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TeamFile {
    /// A folder of Lua plays; the built-in playbook when not given.
    #[serde(default)]
    plays: Option<String>,
    /// The move skill every role moves with.
    move_skill: MoveSkill,
    /// gp_move's policy file; the built-in policy when not given.
    #[serde(default)]
    policy: Option<String>,
    /// A field config (`field_div_*.ron`); the field the team is given (the simulator's in `stp
    /// match`, Division B otherwise) when not given.
    #[serde(default)]
    field: Option<String>,
    /// A robot config (`robot.ron`): the spec of the team's robots, which its plans,
    /// assignment, tracker and ball skills read; the robot the team is given (the simulator's
    /// in `stp match`, the built-in one otherwise) when not given.
    #[serde(default)]
    robot: Option<String>,
}

/// Where a team's plays come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Plays {
    Folder(PathBuf),
    /// The shipped playbook, compiled in.
    Builtin,
    /// The training field's playbook (`plays/training`), compiled in.
    BuiltinTraining,
}

/// A team file read and its paths resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamSetup {
    /// The file, or the built-in one's name.
    pub source: String,
    /// None: no playbook (the robots follow skill requests only).
    pub plays: Option<Plays>,
    pub move_skill: MoveSkill,
    /// None: the built-in policy.
    pub policy: Option<PathBuf>,
    pub field: Option<FieldConfig>,
    pub robot: Option<RobotConfig>,
    /// Folders `POLICY` announcements may name files in, besides the policy file's own
    /// (`stp ai --policy-dir`).
    pub policy_dirs: Vec<PathBuf>,
}

impl TeamSetup {
    /// A team of no file: `move_skill`, no playbook, the built-in policy, the field and robot
    /// it is given.
    pub fn bare(move_skill: MoveSkill) -> TeamSetup {
        TeamSetup {
            source: "no team file".into(),
            plays: None,
            move_skill,
            policy: None,
            field: None,
            robot: None,
            policy_dirs: Vec::new(),
        }
    }

    /// The engine's config for this team as `color`, idling with `idle`; the team's field and
    /// robot, or the ones given when the file names none.
    pub fn team_config(
        &self,
        color: vocab::TeamColor,
        idle: skills::SkillCommand,
        field: &FieldConfig,
        robot: &RobotConfig,
    ) -> crate::TeamConfig {
        let mut config = crate::TeamConfig::new(color, idle, self.move_skill);
        config.field = self.field.clone().unwrap_or_else(|| field.clone());
        config.robot = self.robot.clone().unwrap_or_else(|| robot.clone());
        config
    }
}

const BUILTIN_TEAMS: [(&str, &str); 2] = [
    (
        "team_default.ron",
        include_str!("../../configs/team_default.ron"),
    ),
    ("team_gp.ron", include_str!("../../configs/team_gp.ron")),
];

/// The shipped playbook: every play of `plays/` and its helper modules (`plays/lib`), as
/// compiled in.
const BUILTIN_PLAYS: [(&str, &str); 13] = [
    (
        "lib/formation.lua",
        include_str!("../../plays/lib/formation.lua"),
    ),
    (
        "ball_placement_ours.lua",
        include_str!("../../plays/ball_placement_ours.lua"),
    ),
    ("defense.lua", include_str!("../../plays/defense.lua")),
    ("formation.lua", include_str!("../../plays/formation.lua")),
    (
        "free_kick_ours.lua",
        include_str!("../../plays/free_kick_ours.lua"),
    ),
    (
        "free_kick_theirs.lua",
        include_str!("../../plays/free_kick_theirs.lua"),
    ),
    ("halt.lua", include_str!("../../plays/halt.lua")),
    (
        "kickoff_ours.lua",
        include_str!("../../plays/kickoff_ours.lua"),
    ),
    (
        "kickoff_theirs.lua",
        include_str!("../../plays/kickoff_theirs.lua"),
    ),
    ("offense.lua", include_str!("../../plays/offense.lua")),
    (
        "penalty_ours.lua",
        include_str!("../../plays/penalty_ours.lua"),
    ),
    (
        "penalty_theirs.lua",
        include_str!("../../plays/penalty_theirs.lua"),
    ),
    ("stop.lua", include_str!("../../plays/stop.lua")),
];

/// The shipped playbook's sources, named `plays/<file> (built in)` in errors.
pub fn builtin_plays() -> Vec<(PathBuf, String)> {
    BUILTIN_PLAYS
        .iter()
        .map(|(name, text)| {
            (
                PathBuf::from(format!("plays/{name} (built in)")),
                text.to_string(),
            )
        })
        .collect()
}

/// The training field's playbook (`plays/training`), as compiled in.
pub fn builtin_training_plays() -> Vec<(PathBuf, String)> {
    vec![(
        PathBuf::from("plays/training/train.lua (built in)"),
        include_str!("../../plays/training/train.lua").to_string(),
    )]
}

impl Plays {
    pub fn load(&self) -> Result<Playbook, engine::playbook::PlayError> {
        match self {
            Plays::Folder(dir) => Playbook::load_dir(dir),
            Plays::Builtin => Playbook::from_sources(&builtin_plays()),
            Plays::BuiltinTraining => Playbook::from_sources(&builtin_training_plays()),
        }
    }
}

/// Reads a team file; a shipped file's name not found on disk is the built-in file.
pub fn read(path: &Path) -> Result<TeamSetup, String> {
    match vocab::read_config_file(path) {
        Ok(text) => {
            let dir = path.parent().unwrap_or(Path::new("."));
            parse(&path.display().to_string(), &text, Some(dir))
        }
        // Only a file that is not there is the built-in one; one that cannot be read is an
        // error.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            match BUILTIN_TEAMS.iter().find(|(n, _)| *n == name) {
                Some((n, text)) => parse(&format!("configs/{n} (built in)"), text, None),
                None => Err(format!("{}: {e}", path.display())),
            }
        }
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

/// A team file's text; `dir` resolves its paths (None: the built-in file, whose playbook and
/// policy are the built-in ones).
fn parse(source: &str, text: &str, dir: Option<&Path>) -> Result<TeamSetup, String> {
    // A bare value is taken for `Some` (`plays: "../plays"`, as the files have always said).
    let file: TeamFile = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .map_err(|e| format!("{source}:{e}"))?;
    // A config the file names, read relative to the file and checked by its own type.
    let named = |what: &str, name: &Option<String>| -> Result<Option<(String, String)>, String> {
        match (name, dir) {
            (Some(name), Some(dir)) => {
                let path = dir.join(name);
                let text = vocab::read_config_file(&path)
                    .map_err(|e| format!("{source}: {what} {}: {e}", path.display()))?;
                Ok(Some((path.display().to_string(), text)))
            }
            (Some(name), None) => Err(format!(
                "{source}: {what} {name}: a built-in team names none"
            )),
            (None, _) => Ok(None),
        }
    };
    let field = named("field", &file.field)?
        .map(|(path, text)| FieldConfig::from_ron(&path, &text))
        .transpose()?;
    let robot = named("robot", &file.robot)?
        .map(|(path, text)| RobotConfig::from_ron(&path, &text))
        .transpose()?;
    Ok(TeamSetup {
        source: source.to_string(),
        plays: Some(match (&file.plays, dir) {
            (Some(p), Some(dir)) => Plays::Folder(dir.join(p)),
            _ => Plays::Builtin,
        }),
        move_skill: file.move_skill,
        policy: match (&file.policy, dir) {
            (Some(p), Some(dir)) => Some(dir.join(p)),
            _ => None,
        },
        field,
        robot,
        policy_dirs: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_team_files_are_built_in_with_the_built_in_playbook_and_policy() {
        let setup = read(Path::new("/nowhere/configs/team_gp.ron")).expect("built in");
        assert_eq!(setup.plays, Some(Plays::Builtin));
        assert_eq!(setup.policy, None);
        assert_eq!(setup.move_skill, MoveSkill::GpMove);
        assert!(setup.source.contains("built in"));
        let book = Plays::Builtin.load().expect("the built-in playbook loads");
        assert!(book.play_names().contains(&"offense"));
        // As many plays and modules as the folder has (training and examples aside).
        let lua_in = |dir: &str| {
            std::fs::read_dir(format!("{}/../plays/{dir}", env!("CARGO_MANIFEST_DIR")))
                .expect("plays")
                .filter_map(|e| e.ok())
                .filter(|e| e.path().extension().is_some_and(|x| x == "lua"))
                .count()
        };
        assert_eq!(lua_in("") + lua_in("lib"), BUILTIN_PLAYS.len());
        assert_eq!(book.play_names().len(), lua_in(""));
    }

    #[test]
    fn a_team_file_resolves_its_paths_and_refuses_what_it_does_not_know() {
        let dir = std::env::temp_dir().join(format!("stp-team-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let file = dir.join("team.ron");
        std::fs::write(
            &file,
            "(plays: \"p\", move_skill: \"trajectory_move\", policy: \"x.ron\")",
        )
        .expect("write");
        let setup = read(&file).expect("reads");
        assert_eq!(setup.plays, Some(Plays::Folder(dir.join("p"))));
        assert_eq!(setup.policy, Some(dir.join("x.ron")));
        std::fs::write(&file, "(move_skill: \"trajectory_mov\")").expect("write");
        let e = read(&file).expect_err("unknown move skill");
        assert!(
            e.contains("team.ron:1:") && e.contains("trajectory_mov"),
            "{e}"
        );
        std::fs::write(&file, "(move_skill: \"pd_move\", robots: 3)").expect("write");
        assert!(read(&file).expect_err("unknown field").contains("robots"));
        let _ = std::fs::remove_dir_all(&dir);
        assert!(read(Path::new("/nowhere/team_mine.ron")).is_err());
    }
}

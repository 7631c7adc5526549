//! What one robot runs: its skill, the command the skill was last given, its status, and who
//! chose it (a role, a `SKILL_REQUEST`, or nobody: the idle command).

use tracing::warn;

use crate::skill::{create, Command, Skill, SkillError, SkillRegistry, SkillStatus};

pub(crate) struct Slot<C: Command> {
    pub command: C,
    pub skill: Box<dyn Skill<C>>,
    /// Driven by a `SKILL_REQUEST` until released.
    pub requested: bool,
    /// Last tick's status.
    pub status: SkillStatus,
    /// The role that chose the command (its name), if one did.
    pub role: Option<&'static str>,
    /// The last error taking a command, so it is logged once, not every frame.
    last_error: Option<String>,
}

impl<C: Command> Slot<C> {
    pub fn new(registry: &SkillRegistry<C>, command: C) -> Result<Slot<C>, SkillError> {
        Ok(Slot {
            skill: create(registry, &command)?,
            command,
            requested: false,
            status: SkillStatus::Running,
            role: None,
            last_error: None,
        })
    }

    /// Runs `command`: the running skill takes it when it is the same skill, otherwise a new
    /// skill starts (its status starts as running).
    pub fn ensure(&mut self, registry: &SkillRegistry<C>, command: &C) -> Result<(), SkillError> {
        if self.command == *command {
            return Ok(());
        }
        if self.skill.name() == command.skill_name() {
            self.skill.update(command)?;
        } else {
            self.skill = create(registry, command)?;
            self.status = SkillStatus::Running;
        }
        self.command = command.clone();
        Ok(())
    }

    /// `ensure`, or on an error the idle command, the error logged when it is new.
    pub fn ensure_or_idle(&mut self, registry: &SkillRegistry<C>, command: &C, idle: &C, id: u32) {
        match self.ensure(registry, command) {
            Ok(()) => self.last_error = None,
            Err(e) => {
                let message = e.to_string();
                if self.last_error.as_deref() != Some(message.as_str()) {
                    warn!("robot {id}: {message}; it idles");
                    self.last_error = Some(message);
                }
                if let Err(e) = self.ensure(registry, idle) {
                    warn!("robot {id}: the idle command: {e}");
                }
            }
        }
    }
}

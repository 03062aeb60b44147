//! Atom groups: up to 32 named bit masks, `all` is bit 0.
use crate::bail;
use crate::error::Result;

pub const MAX_GROUP: usize = 32;

#[derive(Debug, Clone)]
pub struct Groups {
    pub names: Vec<Option<String>>,
    /// `group ID dynamic ...`: the membership is reassigned during runs (by the group's
    /// `GROUP_ID` fix, `modify::fix::group`).
    pub dynamic: Vec<bool>,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; MAX_GROUP];
        names[0] = Some("all".to_string());
        Groups {
            names,
            dynamic: vec![false; MAX_GROUP],
        }
    }
}

impl Groups {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.as_deref() == Some(name))
    }

    pub fn find_or_err(&self, name: &str) -> Result<usize> {
        match self.find(name) {
            Some(g) => Ok(g),
            None => bail!("Could not find group ID {}", name),
        }
    }

    pub fn bit(&self, name: &str) -> Result<u32> {
        Ok(1u32 << self.find_or_err(name)?)
    }

    /// Find or create a group, returning its index.
    pub fn find_or_create(&mut self, name: &str) -> Result<usize> {
        if let Some(g) = self.find(name) {
            return Ok(g);
        }
        if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            bail!("Group ID must be alphanumeric or underscore characters");
        }
        match self.names.iter().position(|n| n.is_none()) {
            Some(g) => {
                self.names[g] = Some(name.to_string());
                Ok(g)
            }
            None => bail!("Too many groups"),
        }
    }
}

//! Reading one role entry of a play (`{ role = name, params = { ... } }`) into the role spec
//! type: the entry is handed to serde as a map whose first key is `role`, so an adjacently
//! tagged spec reads the name first and its parameters straight into their struct. (Handed the
//! Lua table itself, serde meets the keys in the table's own order and, when `params` comes
//! first, buffers the whole entry before reading it again: a third of the cost of every play.)

use mlua::{Lua, Table, Value};
use serde::de::{self, DeserializeOwned, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};

/// The entry's spec; without `params`, an empty parameter table (without `role`, serde's
/// "missing field `role`").
pub fn read<R: DeserializeOwned>(lua: &Lua, entry: &Table) -> mlua::Result<R> {
    let role: Value = entry.raw_get("role")?;
    let params: Value = entry.raw_get("params")?;
    R::deserialize(Entry {
        lua,
        role: (!role.is_nil()).then_some(role),
        params: Some(params),
    })
}

struct Entry<'a> {
    lua: &'a Lua,
    /// Taken when their key has been given.
    role: Option<Value>,
    params: Option<Value>,
}

impl<'de> de::Deserializer<'de> for Entry<'_> {
    type Error = mlua::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> mlua::Result<V::Value> {
        visitor.visit_map(self)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map struct enum
        identifier ignored_any
    }
}

impl<'de> MapAccess<'de> for Entry<'_> {
    type Error = mlua::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> mlua::Result<Option<K::Value>> {
        let key = if self.role.is_some() {
            "role"
        } else if self.params.is_some() {
            "params"
        } else {
            return Ok(None);
        };
        seed.deserialize(key.into_deserializer()).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> mlua::Result<V::Value> {
        if let Some(role) = self.role.take() {
            return seed.deserialize(mlua::serde::Deserializer::new(role));
        }
        match self.params.take() {
            Some(Value::Nil) | None => {
                let empty = self.lua.create_table()?;
                seed.deserialize(mlua::serde::Deserializer::new(Value::Table(empty)))
            }
            Some(params) => seed.deserialize(mlua::serde::Deserializer::new(params)),
        }
    }
}

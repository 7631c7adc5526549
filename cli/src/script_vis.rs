//! `vis` in experiment scripts (`stp run`): the plays' drawing calls (docs/viewer.md), and
//! `vis.send{url = .., source = ..}`, which publishes what was drawn since the last send as one
//! `DEBUG` message, so a script can annotate a field a viewer watches (training regions, the
//! targets of a comparison).

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use mlua::{Lua, Table};

/// Installs `vis` with `send` in a script's Lua.
pub fn install(lua: &Lua) -> mlua::Result<()> {
    let buffer = engine::lua_vis::install(lua)?;
    let vis: Table = lua.globals().get("vis")?;
    // One LCM instance per URL, made on the first send to it.
    let instances: Arc<Mutex<BTreeMap<String, lcm_rs::Lcm>>> = Arc::default();
    let sends = Arc::new(std::sync::atomic::AtomicI64::new(0));
    let send = lua.create_function(move |_, options: Option<Table>| {
        let (url, source) = match &options {
            None => (crate::DEFAULT_URL.to_string(), "script".to_string()),
            Some(t) => {
                engine::lua_vis::named_fields("vis.send", t, &["url", "source"])?;
                (
                    t.get::<Option<String>>("url")?
                        .unwrap_or_else(|| crate::DEFAULT_URL.to_string()),
                    t.get::<Option<String>>("source")?
                        .unwrap_or_else(|| "script".to_string()),
                )
            }
        };
        let mut instances = instances
            .lock()
            .map_err(|_| mlua::Error::runtime("vis.send: poisoned"))?;
        if !instances.contains_key(&url) {
            let lcm = lcm_rs::Lcm::new(&url)
                .map_err(|e| mlua::Error::runtime(format!("vis.send: {url}: {e}")))?;
            instances.insert(url.clone(), lcm);
        }
        let Some(lcm) = instances.get(&url) else {
            return Err(mlua::Error::runtime("vis.send: no LCM instance"));
        };
        let drawing = engine::lua_vis::take(&buffer);
        let number = sends.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let message = drawing.into_message(number, 0.0, &source);
        let shapes = message.num_shapes;
        lcm.publish_message(msgs::channels::DEBUG, &message)
            .map_err(|e| mlua::Error::runtime(format!("vis.send: {url}: {e}")))?;
        Ok(shapes)
    })?;
    vis.raw_set("send", send)?;
    Ok(())
}

//! The study's answers in SQLite (rusqlite's bundled library).
//!
//! - The schema is versioned with `PRAGMA user_version` ([`SCHEMA_VERSION`]);
//!   a file of another version, or not a study database, is refused.
//! - WAL journal with `synchronous = FULL`: every answer is its own
//!   transaction, committed (and synced) before [`Store::answer`] returns,
//!   so the HTTP 200 that follows it is never ahead of the disk. A `kill -9`
//!   at any moment loses no acknowledged answer; WAL recovery on the next
//!   open keeps every committed one.
//! - The study's items (ids, options, intended answers) are copied into the
//!   file when it is created, so `study report` and `study export` need only
//!   the database. Serving a different study on an existing file is refused.
//! - One server per file: [`Store::open_exclusive`] takes an advisory lock
//!   on `FILE.lock` (released by the kernel if the server dies).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::{anyhow, bail, Context, Result};
use rusqlite::{params, Connection, OptionalExtension};

use super::file::Study;

pub const SCHEMA_VERSION: i64 = 1;

/// An item as the database keeps it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StoredItem {
    pub id: String,
    pub position: usize,
    pub intended: String,
    pub options: Vec<String>,
}

/// One answer as stored.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Answer {
    pub session: String,
    pub item: String,
    pub answer: String,
    pub rating: Option<u8>,
    pub comment: Option<String>,
    /// Unix milliseconds: when the face was shown (from the page's own
    /// count of how long it was on screen), and when the answer arrived.
    pub shown_ms: Option<i64>,
    pub answered_ms: i64,
}

/// A participant's session.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Session {
    pub id: String,
    /// 1, 2, ...: the order sessions were started in.
    pub number: i64,
    /// The seed of this participant's item order (recorded, so the order
    /// can be re-derived), and the order itself.
    pub seed: u64,
    pub order: Vec<String>,
    pub created_ms: i64,
}

/// What [`Store::answer`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stored {
    New,
    /// The same answer was already stored: nothing changed.
    Same,
    Changed,
    /// A different answer is stored and changes are not allowed.
    Locked,
}

pub struct Store {
    conn: Connection,
    /// Held for the server's life: the lock on `FILE.lock`.
    _lock: Option<File>,
}

pub fn now_ms() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as i64)
}

/// `db` with `suffix` after its name (`.lock`, SQLite's `-wal` and `-shm`).
fn with_suffix(db: &Path, suffix: &str) -> PathBuf {
    let mut name = db.as_os_str().to_owned();
    name.push(suffix);
    PathBuf::from(name)
}

fn lock_path(db: &Path) -> PathBuf {
    with_suffix(db, ".lock")
}

impl Store {
    /// Opens (creating if missing) `db` for a server of `study`, alone: a
    /// second server on the same file is refused.
    pub fn open_exclusive(db: &Path, study: &Study) -> Result<Store> {
        if db.is_dir() {
            bail!(
                "--db {}: a directory; give a file name such as {}",
                db.display(),
                db.join("study.sqlite").display()
            );
        }
        // What this call creates, it removes again if it fails (a full
        // disk left the .sqlite and .lock files behind).
        let lock_file = lock_path(db);
        let created: Vec<PathBuf> = [
            lock_file.clone(),
            db.to_path_buf(),
            with_suffix(db, "-wal"),
            with_suffix(db, "-shm"),
        ]
        .into_iter()
        .filter(|p| !p.exists())
        .collect();
        let opened = Store::open_locked(db, &lock_file, study);
        if opened.is_err() {
            for p in &created {
                let _ = std::fs::remove_file(p);
            }
        }
        opened
    }

    fn open_locked(db: &Path, lock_file: &Path, study: &Study) -> Result<Store> {
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(lock_file)
            .with_context(|| format!("cannot create the lock file {}", lock_file.display()))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "{} is in use by another `fuzzyface study serve` (it holds {}); stop that server first, or give another --db",
                db.display(),
                lock_file.display()
            ),
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(e).with_context(|| format!("cannot lock {}", lock_file.display()))
            }
        }
        let mut store = Store::open_with(db, true)?;
        store._lock = Some(lock);
        store
            .adopt(study)
            .with_context(|| format!("cannot record the study in {}", db.display()))?;
        Ok(store)
    }

    /// Opens an existing database to read (`report`, `export`); works while
    /// a server runs.
    pub fn open_read(db: &Path) -> Result<Store> {
        if !db.is_file() {
            bail!(
                "{}: no such study database; `fuzzyface study serve` creates it",
                db.display()
            );
        }
        Store::open_with(db, false)
    }

    fn open_with(db: &Path, create: bool) -> Result<Store> {
        use rusqlite::OpenFlags;
        let flags = if create {
            OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_CREATE
        } else {
            OpenFlags::SQLITE_OPEN_READ_WRITE
        };
        let conn = Connection::open_with_flags(db, flags | OpenFlags::SQLITE_OPEN_NO_MUTEX)
            .with_context(|| format!("cannot open {}", db.display()))?;
        let ctx = || format!("{}: not a fuzzyface study database", db.display());
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        let version: i64 = conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))
            .with_context(ctx)?;
        let tables: i64 = conn
            .query_row("SELECT count(*) FROM sqlite_master", [], |r| r.get(0))
            .with_context(ctx)?;
        let setup = || format!("cannot set up {}", db.display());
        if version == 0 && tables == 0 && create {
            conn.pragma_update(None, "journal_mode", "WAL")
                .with_context(setup)?;
            conn.execute_batch(SCHEMA)
                .with_context(|| format!("cannot create the tables in {}", db.display()))?;
        } else if version != SCHEMA_VERSION {
            bail!(
                "{}: schema version {version}, but this fuzzyface reads version {SCHEMA_VERSION}{}",
                db.display(),
                if version == 0 {
                    " (is it a fuzzyface study database?)"
                } else {
                    ""
                }
            );
        }
        conn.pragma_update(None, "journal_mode", "WAL")
            .with_context(setup)?;
        conn.pragma_update(None, "synchronous", "FULL")
            .with_context(setup)?;
        conn.pragma_update(None, "foreign_keys", "ON")
            .with_context(setup)?;
        Ok(Store { conn, _lock: None })
    }

    /// Records `study`'s items in a new database, or checks that an
    /// existing one holds the same items.
    fn adopt(&mut self, study: &Study) -> Result<()> {
        let stored = self.items()?;
        let wanted: Vec<StoredItem> = study
            .items
            .iter()
            .enumerate()
            .map(|(position, i)| StoredItem {
                id: i.id.clone(),
                position,
                intended: i.intended.clone(),
                options: i.options.clone(),
            })
            .collect();
        if stored.is_empty() {
            let tx = self.conn.transaction()?;
            for i in &wanted {
                tx.execute(
                    "INSERT INTO item (id, position, intended, options) VALUES (?1, ?2, ?3, ?4)",
                    params![
                        i.id,
                        i.position as i64,
                        i.intended,
                        serde_json::to_string(&i.options)?
                    ],
                )?;
            }
            tx.execute(
                "INSERT INTO study (id, title, created_ms) VALUES (1, ?1, ?2)",
                params![study.title, now_ms()],
            )?;
            tx.commit()?;
            return Ok(());
        }
        let key = |v: &[StoredItem]| {
            let mut v: Vec<_> = v
                .iter()
                .map(|i| (i.id.clone(), i.intended.clone(), i.options.clone()))
                .collect();
            v.sort();
            v
        };
        if key(&stored) != key(&wanted) {
            bail!(
                "the database holds another study's answers (its items: {}); give a new --db for this study",
                stored.iter().map(|i| i.id.as_str()).collect::<Vec<_>>().join(", ")
            );
        }
        Ok(())
    }

    pub fn title(&self) -> Result<String> {
        Ok(self
            .conn
            .query_row("SELECT title FROM study WHERE id = 1", [], |r| r.get(0))
            .optional()?
            .unwrap_or_default())
    }

    pub fn items(&self) -> Result<Vec<StoredItem>> {
        let mut st = self
            .conn
            .prepare("SELECT id, position, intended, options FROM item ORDER BY position")?;
        let rows = st.query_map([], |r| {
            Ok((
                r.get::<_, String>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, String>(2)?,
                r.get::<_, String>(3)?,
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (id, position, intended, options) = row?;
            let options: Vec<String> = serde_json::from_str(&options)
                .map_err(|e| anyhow!("item `{id}`: its stored options are not a JSON list: {e}"))?;
            out.push(StoredItem {
                id,
                position: position as usize,
                intended,
                options,
            });
        }
        Ok(out)
    }

    /// Starts session `id`; `order` gives the seed and the item order of
    /// the session's number (1, 2, ...).
    pub fn new_session(
        &mut self,
        id: &str,
        order: impl FnOnce(i64) -> (u64, Vec<String>),
    ) -> Result<Session> {
        let tx = self.conn.transaction()?;
        let number: i64 = tx.query_row(
            "SELECT coalesce(max(number), 0) + 1 FROM session",
            [],
            |r| r.get(0),
        )?;
        let (seed, order) = order(number);
        let created_ms = now_ms();
        tx.execute(
            "INSERT INTO session (id, number, seed, item_order, created_ms) VALUES (?1, ?2, ?3, ?4, ?5)",
            params![id, number, seed as i64, serde_json::to_string(&order)?, created_ms],
        )?;
        tx.commit()?;
        Ok(Session {
            id: id.to_string(),
            number,
            seed,
            order,
            created_ms,
        })
    }

    /// How many sessions were started.
    pub fn session_count(&self) -> Result<usize> {
        let n: i64 = self
            .conn
            .query_row("SELECT count(*) FROM session", [], |r| r.get(0))?;
        Ok(usize::try_from(n).unwrap_or(usize::MAX))
    }

    pub fn session(&self, id: &str) -> Result<Option<Session>> {
        self.conn
            .query_row(
                "SELECT id, number, seed, item_order, created_ms FROM session WHERE id = ?1",
                [id],
                session_row,
            )
            .optional()?
            .map(|(s, order)| finish_session(s, &order))
            .transpose()
    }

    pub fn sessions(&self) -> Result<Vec<Session>> {
        let mut st = self.conn.prepare(
            "SELECT id, number, seed, item_order, created_ms FROM session ORDER BY number",
        )?;
        let rows = st.query_map([], session_row)?;
        let mut out = Vec::new();
        for row in rows {
            let (s, order) = row?;
            out.push(finish_session(s, &order)?);
        }
        Ok(out)
    }

    /// Stores an answer, committed before it returns (see the module docs).
    pub fn answer(&mut self, a: &Answer, allow_changes: bool) -> Result<Stored> {
        let tx = self
            .conn
            .transaction_with_behavior(rusqlite::TransactionBehavior::Immediate)?;
        let old: Option<(String, Option<u8>, Option<String>)> = tx
            .query_row(
                "SELECT answer, rating, comment FROM answer WHERE session = ?1 AND item = ?2",
                params![a.session, a.item],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
            )
            .optional()?;
        let outcome = match old {
            Some((answer, rating, comment))
                if answer == a.answer && rating == a.rating && comment == a.comment =>
            {
                return Ok(Stored::Same)
            }
            Some(_) if !allow_changes => return Ok(Stored::Locked),
            Some(_) => {
                tx.execute(
                    "UPDATE answer SET answer = ?3, rating = ?4, comment = ?5, shown_ms = ?6, answered_ms = ?7, changes = changes + 1 WHERE session = ?1 AND item = ?2",
                    params![a.session, a.item, a.answer, a.rating, a.comment, a.shown_ms, a.answered_ms],
                )?;
                Stored::Changed
            }
            None => {
                tx.execute(
                    "INSERT INTO answer (session, item, answer, rating, comment, shown_ms, answered_ms) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                    params![a.session, a.item, a.answer, a.rating, a.comment, a.shown_ms, a.answered_ms],
                )?;
                Stored::New
            }
        };
        tx.commit()?;
        Ok(outcome)
    }

    /// Every answer, by session number then item position.
    pub fn answers(&self) -> Result<Vec<Answer>> {
        self.select_answers("", [])
    }

    /// The answers of one session, by item position.
    pub fn answers_of(&self, session: &str) -> Result<Vec<Answer>> {
        self.select_answers("WHERE a.session = ?1", [session])
    }

    fn select_answers<P: rusqlite::Params>(&self, filter: &str, params: P) -> Result<Vec<Answer>> {
        let mut st = self.conn.prepare(&format!(
            "SELECT a.session, a.item, a.answer, a.rating, a.comment, a.shown_ms, a.answered_ms
             FROM answer a JOIN session s ON s.id = a.session JOIN item i ON i.id = a.item
             {filter} ORDER BY s.number, i.position"
        ))?;
        let rows = st.query_map(params, |r| {
            Ok(Answer {
                session: r.get(0)?,
                item: r.get(1)?,
                answer: r.get(2)?,
                rating: r.get(3)?,
                comment: r.get(4)?,
                shown_ms: r.get(5)?,
                answered_ms: r.get(6)?,
            })
        })?;
        Ok(rows.collect::<Result<_, _>>()?)
    }
}

fn session_row(r: &rusqlite::Row) -> rusqlite::Result<(Session, String)> {
    Ok((
        Session {
            id: r.get(0)?,
            number: r.get(1)?,
            seed: r.get::<_, i64>(2)? as u64,
            order: Vec::new(),
            created_ms: r.get(4)?,
        },
        r.get(3)?,
    ))
}

fn finish_session(mut s: Session, order: &str) -> Result<Session> {
    s.order = serde_json::from_str(order).map_err(|e| {
        anyhow!(
            "session {}: its stored item order is not a JSON list: {e}",
            s.id
        )
    })?;
    Ok(s)
}

const SCHEMA: &str = "
BEGIN;
CREATE TABLE study (
    id INTEGER PRIMARY KEY CHECK (id = 1),
    title TEXT NOT NULL,
    created_ms INTEGER NOT NULL
);
CREATE TABLE item (
    id TEXT PRIMARY KEY,
    position INTEGER NOT NULL UNIQUE,
    intended TEXT NOT NULL,
    options TEXT NOT NULL
);
CREATE TABLE session (
    id TEXT PRIMARY KEY,
    number INTEGER NOT NULL UNIQUE,
    seed INTEGER NOT NULL,
    item_order TEXT NOT NULL,
    created_ms INTEGER NOT NULL
);
CREATE TABLE answer (
    session TEXT NOT NULL REFERENCES session(id),
    item TEXT NOT NULL REFERENCES item(id),
    answer TEXT NOT NULL,
    rating INTEGER CHECK (rating BETWEEN 1 AND 7),
    comment TEXT,
    shown_ms INTEGER,
    answered_ms INTEGER NOT NULL,
    changes INTEGER NOT NULL DEFAULT 0,
    PRIMARY KEY (session, item)
);
PRAGMA user_version = 1;
COMMIT;
";

//! The mission the boat sails, from the boat: downloaded at connect with the link's mission
//! client ([`link::mission::protocol::MissionClient`]: the MISSION list, then the FENCE list,
//! which holds the safety zone), and read back into a mission by the link's mapping
//! ([`link::mission::from_items`]), which validates it as the boat does.
//!
//! The lists are assembled from what the boat sends (MISSION_COUNT, then MISSION_ITEM_INT by
//! sequence number), whoever asked: in a live session the client asks; in a replay the log
//! holds the boat's answers, and the same assembly reads them (nothing is sent). Sans-IO: the
//! time comes in, the messages to send go out.

use std::collections::{BTreeMap, VecDeque};
use std::time::Duration;

use contract::mission::Mission;
use link::dialect::generated::{MavMessage, MavMissionType};
use link::mission::protocol::client::{ClientEvent, MissionClient, describe};
use link::mission::{Item, MissionItems, from_items};

/// The lists downloaded, in order: the tasks, then the safety zone.
const LISTS: [MavMissionType; 2] = [
    MavMissionType::MAV_MISSION_TYPE_MISSION,
    MavMissionType::MAV_MISSION_TYPE_FENCE,
];

/// Where the download is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Download {
    /// Not started (no boat heard yet, or a replay).
    Idle,
    /// Asking for the lists.
    Running,
    /// The mission came and was read.
    Done,
    /// It failed: why.
    Failed(String),
}

/// One list as the boat sends it.
#[derive(Debug, Clone, Default, PartialEq)]
struct List {
    items: Vec<Option<Item>>,
}

impl List {
    fn complete(&self) -> Option<Vec<Item>> {
        self.items.iter().copied().collect()
    }
}

/// An upload of the operator's: the lists still to send, and whether one is under way.
#[derive(Debug, Clone, Default)]
struct UploadRun {
    queue: VecDeque<(MavMissionType, Vec<Item>)>,
    active: bool,
}

/// The boat's mission, as it arrives.
#[derive(Debug, Clone)]
pub struct BoatMission {
    client: Option<MissionClient>,
    lists: BTreeMap<u32, List>,
    /// Where the download is.
    pub state: Download,
    built: bool,
    upload: Option<UploadRun>,
}

impl Default for BoatMission {
    fn default() -> Self {
        Self {
            client: None,
            lists: BTreeMap::new(),
            state: Download::Idle,
            built: false,
            upload: None,
        }
    }
}

/// What a message did to the mission.
#[derive(Debug, Clone, PartialEq)]
pub enum MissionNews {
    /// The boat's mission, complete and valid.
    Mission(Box<Mission>),
    /// The download failed, or the lists do not make a valid mission: why.
    Failed(String),
    /// The operator's upload was accepted, every list of it (the mission is downloaded again).
    Uploaded,
    /// The operator's upload failed: why (the boat's MISSION_ACK, or no answer).
    UploadFailed(String),
}

impl BoatMission {
    /// Starts downloading from `boat` (system, component) at `now`.
    pub fn start(&mut self, boat: (u8, u8), now: Duration) {
        let mut client = MissionClient::new(boat.0, boat.1);
        self.lists.clear();
        self.built = false;
        self.state = match client.download(LISTS[0], now) {
            Ok(()) => Download::Running,
            Err(e) => Download::Failed(e.to_string()),
        };
        self.client = Some(client);
    }

    /// Whether an upload of the operator's is waiting or under way.
    pub fn uploading(&self) -> bool {
        self.upload.is_some()
    }

    /// Starts uploading `lists` (in order, each a mission type and its items) at `now`, once
    /// the transfer under way (the download at connect) is over; the messages go out from
    /// [`Self::poll`]. An error when no boat was heard yet or an upload is under way.
    pub fn upload(
        &mut self,
        lists: Vec<(MavMissionType, Vec<Item>)>,
        now: Duration,
    ) -> Result<(), String> {
        if self.client.is_none() {
            return Err("no boat heard yet".into());
        }
        if self.upload.is_some() {
            return Err("an upload is under way".into());
        }
        self.upload = Some(UploadRun {
            queue: lists.into(),
            active: false,
        });
        match self.advance_upload(now) {
            Some(MissionNews::UploadFailed(why)) => Err(why),
            _ => Ok(()),
        }
    }

    /// Sends the next list of the upload when the client is free.
    fn advance_upload(&mut self, now: Duration) -> Option<MissionNews> {
        let c = self.client.as_mut()?;
        let run = self.upload.as_mut()?;
        if run.active || c.busy() {
            return None;
        }
        let Some((mission_type, items)) = run.queue.pop_front() else {
            // Every list accepted: download what the boat now sails.
            self.upload = None;
            self.lists.clear();
            self.built = false;
            self.state = match c.download(LISTS[0], now) {
                Ok(()) => Download::Running,
                Err(e) => Download::Failed(e.to_string()),
            };
            return Some(MissionNews::Uploaded);
        };
        match c.upload(mission_type, items, now) {
            Ok(()) => {
                run.active = true;
                None
            }
            Err(e) => {
                self.upload = None;
                Some(MissionNews::UploadFailed(e.to_string()))
            }
        }
    }

    /// The messages to send at `now` (requests, and their retries on timeouts).
    pub fn poll(&mut self, now: Duration) -> (Vec<MavMessage>, Option<MissionNews>) {
        let Some(c) = &mut self.client else {
            return (Vec::new(), None);
        };
        c.poll(now);
        let news = self.client_events(now);
        let news = news.or_else(|| self.advance_upload(now));
        let out = self
            .client
            .as_mut()
            .map(MissionClient::take_outgoing)
            .unwrap_or_default();
        (out, news)
    }

    /// A message from the boat at `now`: the mission when it is complete.
    pub fn feed(&mut self, msg: &MavMessage, now: Duration) -> Option<MissionNews> {
        match msg {
            MavMessage::MISSION_COUNT(c) if LISTS.contains(&c.mission_type) => {
                self.lists.insert(
                    c.mission_type as u32,
                    List {
                        items: vec![None; usize::from(c.count)],
                    },
                );
                self.built = false;
            }
            MavMessage::MISSION_ITEM_INT(m) => {
                if let Some(slot) = self
                    .lists
                    .get_mut(&(m.mission_type as u32))
                    .and_then(|l| l.items.get_mut(usize::from(m.seq)))
                {
                    *slot = Some(Item::from(m));
                }
            }
            _ => {}
        }
        if let Some(c) = &mut self.client {
            c.feed(msg, now);
        }
        let news = self.client_events(now);
        news.or_else(|| self.build())
            .or_else(|| self.advance_upload(now))
    }

    fn client_events(&mut self, now: Duration) -> Option<MissionNews> {
        let c = self.client.as_mut()?;
        let mut news = None;
        for e in c.take_events() {
            match e {
                ClientEvent::Downloaded { mission_type, .. } => {
                    let next = LISTS.iter().skip_while(|t| **t != mission_type).nth(1);
                    if let Some(next) = next
                        && let Err(e) = c.download(*next, now)
                    {
                        self.state = Download::Failed(e.to_string());
                        news = Some(MissionNews::Failed(e.to_string()));
                    }
                }
                ClientEvent::Uploaded { .. } => {
                    if let Some(run) = &mut self.upload {
                        run.active = false;
                    }
                }
                ClientEvent::Failed { .. } => {
                    let why = describe(&e);
                    if self.upload.as_ref().is_some_and(|r| r.active) {
                        self.upload = None;
                        news = Some(MissionNews::UploadFailed(why));
                    } else {
                        self.state = Download::Failed(why.clone());
                        news = Some(MissionNews::Failed(why));
                    }
                }
                _ => {}
            }
        }
        news
    }

    /// The mission, once every list is complete (once per set of lists).
    fn build(&mut self) -> Option<MissionNews> {
        if self.built {
            return None;
        }
        let mission = self.lists.get(&(LISTS[0] as u32))?.complete()?;
        let fence = self.lists.get(&(LISTS[1] as u32))?.complete()?;
        self.built = true;
        let items = MissionItems {
            mission,
            fence,
            rally: Vec::new(),
        };
        Some(match from_items(&items, "boat") {
            Ok(m) => {
                self.state = Download::Done;
                MissionNews::Mission(Box::new(m))
            }
            Err(e) => {
                let why = format!("the boat's mission does not read: {e}");
                self.state = Download::Failed(why.clone());
                MissionNews::Failed(why)
            }
        })
    }
}

//! Every status change is a `tracing` event carrying the node path.

use std::sync::{Arc, Mutex};

use arbor::bt::{Loader, ManualClock, Registry};
use tracing::field::{Field, Visit};
use tracing_subscriber::Layer;
use tracing_subscriber::layer::{Context, SubscriberExt};

#[derive(Clone, Default)]
struct Capture(Arc<Mutex<Vec<(String, String, String)>>>);

struct Fields(String, String, String);
impl Visit for Fields {
    fn record_debug(&mut self, f: &Field, v: &dyn std::fmt::Debug) {
        if f.name() == "node" {
            self.0 = format!("{v:?}")
        }
    }
    fn record_str(&mut self, f: &Field, v: &str) {
        match f.name() {
            "from" => self.1 = v.to_owned(),
            "to" => self.2 = v.to_owned(),
            _ => {}
        }
    }
}

impl<S: tracing::Subscriber> Layer<S> for Capture {
    fn on_event(&self, e: &tracing::Event<'_>, _: Context<'_, S>) {
        if e.metadata().target() == "arbor::bt" {
            let mut f = Fields(String::new(), String::new(), String::new());
            e.record(&mut f);
            self.0.lock().unwrap().push((f.0, f.1, f.2));
        }
    }
}

#[test]
fn status_changes_are_trace_events_with_the_node_path() {
    let cap = Capture::default();
    let subscriber = tracing_subscriber::registry().with(
        cap.clone()
            .with_filter(tracing_subscriber::filter::LevelFilter::TRACE),
    );
    tracing::subscriber::with_default(subscriber, || {
        // Callsites cache whether any subscriber wants them; another test's scoped subscriber,
        // set and dropped on another thread meanwhile, can leave this one's cached as unwanted.
        // Asked again here, with this subscriber in place.
        tracing::callsite::rebuild_interest_cache();
        let r: Registry<ManualClock> = Registry::new();
        let src = "version: 1\ntree:\n  sequence:\n    - always_success\n    - inverter: always_failure\n";
        let plan = Loader::new(&r).plan_str("t.yaml", src).unwrap();
        let mut tree = plan.build(&r).unwrap();
        tree.tick(&mut ManualClock::default());
    });
    let events = cap.0.lock().unwrap().clone();
    let got: Vec<(&str, &str, &str)> = events
        .iter()
        .map(|(n, f, t)| (n.as_str(), f.as_str(), t.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            // A control node runs before its children change, as in BehaviorTree.CPP.
            ("tree/sequence", "idle", "running"),
            ("tree/sequence[0]/always_success", "idle", "success"),
            ("tree/sequence[1]/inverter", "idle", "running"),
            (
                "tree/sequence[1]/inverter/always_failure",
                "idle",
                "failure"
            ),
            // A finishing node resets its children before its own status is recorded.
            (
                "tree/sequence[1]/inverter/always_failure",
                "failure",
                "idle"
            ),
            ("tree/sequence[1]/inverter", "running", "success"),
            ("tree/sequence[0]/always_success", "success", "idle"),
            ("tree/sequence[1]/inverter", "success", "idle"),
            ("tree/sequence", "running", "success"),
        ]
    );
}

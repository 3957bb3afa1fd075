//! [`SharedHand`]: the hand a `Hand` JS object and the viewers showing it
//! share, with a revision number and the watchers that hear of each change.

use std::cell::{Cell, Ref, RefCell, RefMut};
use std::rc::{Rc, Weak};

use crate::hand::Hand;

/// A hand as JS objects hold it: a `Hand` JS object and any `Viewer`
/// showing it share one, so a viewer sees every change made through the
/// hand (and redraws), and freeing one JS object leaves the others working.
pub(crate) struct SharedHand {
    hand: RefCell<Hand>,
    /// Bumped by every call that may change the hand.
    revision: Cell<u64>,
    /// Called after every such bump (viewers schedule a frame).
    watchers: RefCell<Vec<Weak<dyn Fn()>>>,
    /// The revision of the last step of a viewer's preset animation: other
    /// viewers draw it but do not make an undo step of every frame.
    tween_revision: Cell<u64>,
}

impl SharedHand {
    pub(crate) fn new(hand: Hand) -> Rc<SharedHand> {
        Rc::new(SharedHand {
            hand: RefCell::new(hand),
            revision: Cell::new(0),
            watchers: RefCell::new(Vec::new()),
            tween_revision: Cell::new(u64::MAX),
        })
    }

    /// The hand, for reading. Panics if it is being changed: no caller
    /// holds a borrow while calling out to JavaScript, so none is.
    pub(crate) fn get(&self) -> Ref<'_, Hand> {
        self.hand.borrow()
    }

    /// The hand, for changing, without telling the watchers (a viewer's
    /// own per-frame `update()`).
    pub(crate) fn get_mut_quiet(&self) -> RefMut<'_, Hand> {
        self.hand.borrow_mut()
    }

    /// The hand, for changing; the watchers hear of it.
    pub(crate) fn get_mut(&self) -> RefMut<'_, Hand> {
        self.touch();
        self.hand.borrow_mut()
    }

    pub(crate) fn revision(&self) -> u64 {
        self.revision.get()
    }

    /// Marks the hand changed and wakes the watchers.
    pub(crate) fn touch(&self) {
        self.revision.set(self.revision.get() + 1);
        // Called once a frame during an animation, so it allocates nothing
        // (the watchers are not collected into a list). Each watcher is
        // called with nothing borrowed, as it may watch or unwatch.
        self.watchers.borrow_mut().retain(|f| f.strong_count() > 0);
        for i in 0.. {
            let Some(f) = self.watchers.borrow().get(i).map(Weak::clone) else {
                break;
            };
            if let Some(f) = f.upgrade() {
                f();
            }
        }
    }

    /// Marks the hand changed by a step of a preset animation.
    pub(crate) fn touch_tween(&self) {
        self.touch();
        self.tween_revision.set(self.revision.get());
    }

    /// Whether the last change was a step of a preset animation.
    pub(crate) fn tweening(&self) -> bool {
        self.tween_revision.get() == self.revision.get()
    }

    /// Calls `f` after every change (once, however often it is asked).
    pub(crate) fn watch(&self, f: &Rc<dyn Fn()>) {
        let mut w = self.watchers.borrow_mut();
        let g = Rc::downgrade(f);
        if !w.iter().any(|x| Weak::ptr_eq(x, &g)) {
            w.push(g);
        }
    }

    /// Stops calling `f`.
    pub(crate) fn unwatch(&self, f: &Rc<dyn Fn()>) {
        let g = Rc::downgrade(f);
        self.watchers.borrow_mut().retain(|x| !Weak::ptr_eq(x, &g));
    }
}

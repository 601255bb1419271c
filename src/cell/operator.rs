//! The referee of a real cell. Nothing but a person sees where the objects went, so
//! [`OperatorReferee`] asks: how many objects the bin holds at the start (unless given), and
//! after every attempt how many reached the drop zone and how many left the bin elsewhere. The
//! default answer (Enter) is the gripper's account of the attempt, which [`WitnessGripper`]
//! keeps: one object to the drop zone when the gripper closed on something and still held it
//! over the drop zone (`PickExecution::carried`), none otherwise, and none knocked out.
//! Without an operator (`binpick cell --yes`) the gripper's account is the answer; the log then
//! holds the gripper's word, which misses knocked-out objects and double picks.

use std::cell::RefCell;
use std::io::{BufRead, Write};
use std::rc::Rc;

use super::execute::PickExecution;
use super::ports::{Gripper, GripperError, GripperState};
use super::trials::{Census, Referee};

/// What the gripper said during one attempt.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GripperAccount {
    /// After closing at the grasp.
    pub at_grasp: Option<GripperState>,
    /// The first reading after that (over the drop zone, before opening).
    pub at_drop: Option<GripperState>,
}

impl GripperAccount {
    /// Objects the gripper says it carried to the drop zone: 0 or 1.
    pub fn carried(&self) -> usize {
        match (self.at_grasp, self.at_drop) {
            (Some(at_grasp), Some(at_drop)) => usize::from(PickExecution { at_grasp, at_drop }.carried()),
            _ => 0,
        }
    }

    fn describe(&self) -> &'static str {
        match (self.at_grasp, self.carried()) {
            (None, _) => "the gripper did not close",
            (Some(_), 1) => "the gripper held an object to the drop zone",
            (Some(g), _) if g.object == super::ports::ObjectStatus::Holding => "the gripper lost its object on the way",
            (Some(_), _) => "the gripper closed on nothing",
        }
    }
}

/// A gripper that notes its readings into a shared [`GripperAccount`] for the referee.
pub struct WitnessGripper<G: Gripper> {
    inner: G,
    account: Rc<RefCell<GripperAccount>>,
}

impl<G: Gripper> WitnessGripper<G> {
    /// Wraps `inner` with an empty account.
    pub fn new(inner: G) -> Self {
        WitnessGripper { inner, account: Rc::default() }
    }

    /// The account the referee reads (and resets after each attempt).
    pub fn account(&self) -> Rc<RefCell<GripperAccount>> {
        self.account.clone()
    }
}

impl<G: Gripper> Gripper for WitnessGripper<G> {
    fn close(&mut self) -> Result<GripperState, GripperError> {
        let state = self.inner.close()?;
        *self.account.borrow_mut() = GripperAccount { at_grasp: Some(state), at_drop: None };
        Ok(state)
    }

    fn open(&mut self) -> Result<GripperState, GripperError> {
        self.inner.open()
    }

    fn state(&mut self) -> Result<GripperState, GripperError> {
        let state = self.inner.state()?;
        let mut account = self.account.borrow_mut();
        if account.at_grasp.is_some() && account.at_drop.is_none() {
            account.at_drop = Some(state);
        }
        Ok(state)
    }
}

/// Asks a person (`input` / `output`: stdin and stdout), or, with no `input`, takes the
/// gripper's account. Objects are labelled 1..=n in the order they leave the bin.
pub struct OperatorReferee<R: BufRead, W: Write> {
    input: Option<R>,
    output: W,
    account: Rc<RefCell<GripperAccount>>,
    /// Objects at the start: `None` asks the operator.
    objects: Option<usize>,
    census: Option<Census>,
    attempt: u32,
}

impl<R: BufRead, W: Write> OperatorReferee<R, W> {
    /// A referee asking on `input` / `output` (no `input`: the gripper's account in `account` decides);
    /// `objects` is the count at the start, `None` to ask for it.
    pub fn new(input: Option<R>, output: W, objects: Option<usize>, account: Rc<RefCell<GripperAccount>>) -> Self {
        OperatorReferee { input, output, account, objects, census: None, attempt: 0 }
    }

    /// A count from the operator, at most `max`: `default` on Enter (without one the question
    /// is asked again) and at the end of the input, with a note; anything else is asked again.
    fn ask(&mut self, question: &str, default: Option<usize>, max: usize) -> usize {
        let Some(input) = self.input.as_mut() else {
            let n = default.unwrap_or(0);
            let _ = writeln!(self.output, "{question} {n} (the gripper's account)");
            return n;
        };
        loop {
            let shown = default.map_or_else(String::new, |d| format!(" [{d}]"));
            let _ = write!(self.output, "{question}{shown} ");
            let _ = self.output.flush();
            let mut line = String::new();
            if matches!(input.read_line(&mut line), Ok(0) | Err(_)) {
                let n = default.unwrap_or(0);
                let _ = writeln!(self.output, "\n(no answer: {n})");
                return n;
            }
            match (line.trim(), default) {
                ("", Some(d)) => return d,
                (text, _) => match text.parse::<usize>() {
                    Ok(n) if n <= max => return n,
                    _ => {
                        let _ = writeln!(self.output, "give a whole number from 0 to {max}");
                    }
                },
            }
        }
    }
}

impl<R: BufRead, W: Write> Referee for OperatorReferee<R, W> {
    fn census(&mut self) -> Census {
        if let Some(census) = &self.census {
            return census.clone();
        }
        let objects = match self.objects {
            Some(n) => n,
            None => self.ask("How many objects are in the bin?", None, 1000),
        };
        let census = Census { in_bin: (1..=objects as u32).collect(), ..Census::default() };
        self.census = Some(census.clone());
        census
    }

    fn clear_outside_bin(&mut self) -> Census {
        let mut in_bin = self.census().in_bin;
        let account = std::mem::take(&mut *self.account.borrow_mut());
        let _ = writeln!(self.output, "attempt {}: {}.", self.attempt, account.describe());
        self.attempt += 1;
        let left = in_bin.len();
        let dropped = self.ask("  objects it put into the drop zone?", Some(account.carried().min(left)), left);
        let knocked = self.ask("  objects that left the bin anywhere else?", Some(0), left - dropped);
        let in_drop_zone: Vec<u32> = in_bin.drain(..dropped).collect();
        let elsewhere: Vec<u32> = in_bin.drain(..knocked).collect();
        if dropped + knocked > 0 && self.input.is_some() {
            let _ = writeln!(self.output, "  take them out of the cell before the next attempt.");
        }
        self.census = Some(Census { in_bin: in_bin.clone(), ..Census::default() });
        Census { in_bin, in_drop_zone, elsewhere }
    }
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;
    use crate::cell::doubles::RecordingGripper;
    use crate::cell::ports::ObjectStatus;

    fn holding() -> RecordingGripper {
        RecordingGripper::closing_on(GripperState { opening: 0.04, object: ObjectStatus::Holding })
    }

    /// A pick as `execute_pick` reads the gripper: close, state over the drop zone, open.
    fn pick(gripper: &mut impl Gripper) {
        gripper.close().unwrap();
        gripper.state().unwrap();
        gripper.open().unwrap();
        gripper.state().unwrap();
    }

    #[test]
    fn without_an_operator_the_gripper_account_decides() {
        let mut gripper = WitnessGripper::new(holding());
        let mut out = Vec::new();
        let mut referee = OperatorReferee::new(None::<Cursor<&[u8]>>, &mut out, Some(2), gripper.account());
        assert_eq!(referee.census().in_bin, [1, 2]);
        pick(&mut gripper);
        let after = referee.clear_outside_bin();
        assert_eq!((after.in_drop_zone, after.in_bin.clone()), (vec![1], vec![2]));
        // Nothing closed in the next attempt (no grasp found): nothing left the bin.
        let after = referee.clear_outside_bin();
        assert_eq!((after.in_drop_zone.len(), after.in_bin), (0, vec![2]));
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("held an object to the drop zone") && text.contains("did not close"), "{text}");
    }

    #[test]
    fn the_operator_answers_override_the_gripper_and_bad_answers_are_asked_again() {
        let mut gripper = WitnessGripper::new(holding());
        // Enter (no default: asked again), 3 objects; attempt 0: Enter (the gripper's 1), 1 knocked out; attempt 1: "x", "9",
        // then 0 in the drop zone, and the end of the input (the default, 0).
        let input = Cursor::new(&b"\n3\n\n1\nx\n9\n0\n"[..]);
        let mut out = Vec::new();
        let mut referee = OperatorReferee::new(Some(input), &mut out, None, gripper.account());
        assert_eq!(referee.census().in_bin.len(), 3);
        pick(&mut gripper);
        let after = referee.clear_outside_bin();
        assert_eq!((after.in_drop_zone.len(), after.elsewhere.len(), after.in_bin.len()), (1, 1, 1));
        pick(&mut gripper);
        let after = referee.clear_outside_bin();
        assert_eq!((after.in_drop_zone.len(), after.elsewhere.len(), after.in_bin.len()), (0, 0, 1));
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.matches("give a whole number from 0 to 1\n").count(), 2, "{text}");
        assert_eq!(text.matches("How many objects are in the bin?").count(), 2, "{text}");
    }
}

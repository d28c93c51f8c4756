//! The message an error prints: its chain of causes, each clause said once.
//!
//! An error names where (a file, a line, a field) and what, and the errors it wraps name theirs:
//! printed link by link, a wrapper that also says its cause, or a context that repeats a file
//! the error already names, would say the same clause twice (`x.yaml: missing field `origin`:
//! x.yaml: missing field `origin``). [`said_once`] splits every link of the chain into its
//! clauses (at `": "`) and keeps each clause where it first appears, so the message reads
//! outermost first and says each thing once, however many layers wrap it.
//!
//! ```ignore
//! let err = anyhow::anyhow!("x.yaml: missing field `origin`").context("x.yaml");
//! assert_eq!(said_once(&err), "x.yaml: missing field `origin`");
//! ```

/// The chain of `err`, outermost first, joined by `": "`, with every clause that an outer
/// link already said left out.
pub fn said_once(err: &anyhow::Error) -> String {
    let mut clauses: Vec<String> = Vec::new();
    for link in err.chain() {
        for clause in link.to_string().split(": ") {
            if !clause.is_empty() && !clauses.iter().any(|said| said == clause) {
                clauses.push(clause.to_owned());
            }
        }
    }
    clauses.join(": ")
}

#[cfg(test)]
mod tests {
    use super::said_once;

    /// A wrapper that prints its source and also returns it as the chain's next link.
    #[derive(Debug)]
    struct Wrapper(std::io::Error);

    impl std::fmt::Display for Wrapper {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "scenario.toml: {}", self.0)
        }
    }

    impl std::error::Error for Wrapper {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_cause_the_wrapper_prints_is_said_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let err = anyhow::Error::new(Wrapper(io)).context("cannot read scenario.toml");
        assert_eq!(
            said_once(&err),
            "cannot read scenario.toml: scenario.toml: no such file"
        );
    }

    #[test]
    fn a_context_that_repeats_the_file_is_said_once() {
        let err = anyhow::anyhow!("x.yaml: missing field `origin`").context("x.yaml");
        assert_eq!(said_once(&err), "x.yaml: missing field `origin`");
    }

    /// The project's own wrappers say their cause in their message and do not return it as a
    /// source too: printed as a chain, they would say it twice without [`said_once`].
    #[test]
    fn file_errors_say_their_cause_once_in_the_chain_itself() {
        use std::error::Error as _;
        let dir = tempfile::tempdir().expect("a temporary folder");
        let scenario = dir.path().join("s.toml");
        std::fs::write(
            &scenario,
            "map = \"nope.yaml\"\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\n[team]\nrobots = 1\n",
        )
        .expect("written");
        let missing_map = mrbp_sim::Scenario::load(&scenario, None).expect_err("no map");
        let missing_file =
            mrbp_sim::Scenario::load(&dir.path().join("no.toml"), None).expect_err("no file");
        let map = mrbp_cos::load_map(&dir.path().join("no.yaml")).expect_err("no map");
        assert!(missing_map.source().is_none(), "{missing_map}");
        assert!(missing_file.source().is_none(), "{missing_file}");
        assert!(map.source().is_none(), "{map}");
        let err = anyhow::Error::new(missing_map);
        assert_eq!(said_once(&err), format!("{err:#}"));
    }

    #[test]
    fn a_chain_without_repeats_is_printed_whole() {
        let err = anyhow::anyhow!("the start (-5, 1) is off the map")
            .context("s.toml: field `start`")
            .context("cannot plan");
        assert_eq!(
            said_once(&err),
            "cannot plan: s.toml: field `start`: the start (-5, 1) is off the map"
        );
    }
}

//! `catcher` command line: thin glue from arguments to library calls.
//! Exit status: 0 ok, 1 runtime failure, 2 bad input (case file, arguments).

mod cli;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("error: {e:#}");
            let bad_input = e.chain().any(|c| {
                c.downcast_ref::<catcher::case::CaseError>().is_some()
                    || c.downcast_ref::<cli::UsageError>().is_some()
                    || c.downcast_ref::<catcher::study::StudyError>().is_some_and(|s| s.is_bad_input())
            });
            std::process::exit(if bad_input { 2 } else { 1 });
        }
    }
}

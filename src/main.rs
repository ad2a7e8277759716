//! `catcher` command line: thin glue from arguments to library calls.
//! Exit status: 0 ok, 1 runtime failure, 2 bad input (case file, arguments).

mod cli;

use clap::Parser;

/// A reader that closed the pipe (`catcher … | head`) ends the output, as it
/// does for other command-line tools: quietly, with the shell's status for
/// SIGPIPE, not with a panic.
fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() {
    quiet_on_closed_pipe();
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

fn main() {
    // Untrusted files are read first in a bounded child process of this binary.
    uavsec::io::read_untrusted_in_child_process();
    std::process::exit(uavsec::cli::run(std::env::args_os()));
}

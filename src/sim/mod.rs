//! Link-level Monte-Carlo simulator.

//! The simulated cell: the rapier world of table, bin and objects, and the simulated scanner.

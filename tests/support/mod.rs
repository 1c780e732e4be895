pub mod fmi;
pub mod fmi2_table;

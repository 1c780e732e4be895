pub mod budget;
pub mod corpus;
pub mod fmi;
pub mod fmi2_table;
pub mod host;

pub mod budget;
pub mod corpus;
pub mod fmi;
pub mod host;

pub mod fmi;

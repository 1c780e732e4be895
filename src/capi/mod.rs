//! Native C API (`crf_*`) over the pure core.

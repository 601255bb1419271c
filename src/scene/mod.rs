//! Scene specs (YAML) and their generation: seeded piles and packed layouts in the bin.

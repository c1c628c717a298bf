objects: &loop {O1: [*loop]}

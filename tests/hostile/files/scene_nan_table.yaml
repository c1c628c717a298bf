table: {size: [.nan, 0.5]}

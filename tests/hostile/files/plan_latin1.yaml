objects: {O1: [bléu]}

name: "arm
convention: modified
joints: []

shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.2, mass: 1}
ankle: {}
phase: {schedule: time, transitions: [{start: 2}, {start: 1}]}

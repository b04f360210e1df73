# expect: 2:1: a scenario is a mapping of keys
just some text

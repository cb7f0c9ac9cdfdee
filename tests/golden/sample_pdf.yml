pages: 39

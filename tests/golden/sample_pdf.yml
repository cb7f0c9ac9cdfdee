pages: 13

// plots sources land here

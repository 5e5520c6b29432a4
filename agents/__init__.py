"""dexgrasp_agents"""
